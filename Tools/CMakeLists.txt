# Command-line tools: tetspan-render (TetSpan core or VTK's mappers offscreen) and tetspan-compare
# (image error metrics). Both write/read images with OpenImageIO.
find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 even when OpenCV's headers are not
# installed, which CMake rejects; keep only the include directories that exist.
foreach (oiio_target IN ITEMS OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if (TARGET ${oiio_target})
    get_target_property(oiio_dirs ${oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
    if (oiio_dirs)
      set(oiio_existing)
      foreach (dir IN LISTS oiio_dirs)
        if (EXISTS "${dir}")
          list(APPEND oiio_existing "${dir}")
        endif ()
      endforeach ()
      set_target_properties(${oiio_target} PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${oiio_existing}")
    endif ()
  endif ()
endforeach ()

add_library(TetSpanToolsImage STATIC TetSpanToolsImage.cxx)
target_include_directories(TetSpanToolsImage PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(TetSpanToolsImage PRIVATE OpenImageIO::OpenImageIO)

add_executable(tetspan-compare tetspan-compare.cxx)
target_link_libraries(tetspan-compare PRIVATE TetSpanToolsImage TetSpanCore)

add_executable(tetspan-render
  tetspan-render.cxx
  TetSpanRenderBackends.cxx
  TetSpanRenderOptionTable.cxx
  TetSpanRenderOptions.cxx
  TetSpanRenderReport.cxx
  TetSpanRenderScene.cxx
  TetSpanRenderTransferFunction.cxx
  TetSpanRenderVTKBackends.cxx)
target_link_libraries(tetspan-render PRIVATE
  TetSpanToolsImage TetSpan::Renderers TetSpan::Filters TetSpanCore OpenImageIO::OpenImageIO
  VTK::CommonCore VTK::CommonDataModel VTK::IOLegacy VTK::IOXML VTK::IOParallel
  VTK::FiltersGeneral VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::jsoncpp)
target_compile_definitions(tetspan-render PRIVATE
  "TETSPAN_TOOLS_PARAVIEW_VERSION=\"${ParaView_VERSION}\""
  "TETSPAN_TOOLS_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"")
# Factories for the OpenGL implementations (projected tetrahedra, ray-cast image display helper).
vtk_module_autoinit(TARGETS tetspan-render MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

install(TARGETS tetspan-render tetspan-compare RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tetspan-render PRIVATE -Wall -Wextra)
  target_compile_options(tetspan-compare PRIVATE -Wall -Wextra)
  target_compile_options(TetSpanToolsImage PRIVATE -Wall -Wextra)
endif ()
