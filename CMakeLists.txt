cmake_minimum_required(VERSION 3.16)
project(TetSpan VERSION 0.1.0 LANGUAGES C CXX)

# Release with optimisation unless the caller chose otherwise.
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Build type" FORCE)
endif ()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# The VTK-free core (mesh, Screen, rasterizer, integrators, algorithms) can be built alone,
# e.g. for sanitizer builds that must not pull in ParaView.
option(TETSPAN_CORE_ONLY "Build only the VTK-free renderer core and its tests" OFF)
option(TETSPAN_ENABLE_SANITIZERS "Build the core with AddressSanitizer and UBSan" OFF)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

if (TETSPAN_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif ()

include(CTest)

add_subdirectory(Renderers/Core)

if (NOT TETSPAN_CORE_ONLY)
  find_package(ParaView 5.11 REQUIRED
    COMPONENTS RemotingCore RemotingServerManager RemotingViews VTKExtensionsCore
    # The GUI auto-start in Plugin/ links pqComponents; asking for it here also finds the
    # third-party packages its dependencies link (their targets are scoped to this directory).
    OPTIONAL_COMPONENTS pqComponents pqCore RemotingApplication)
  find_package(Threads REQUIRED)
  # A static plugin archive cannot be loaded by LoadPlugin.
  set(BUILD_SHARED_LIBS ON)

  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  tetspan_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS ${tetspan_plugins}
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    TARGET TetSpan_plugins)

  # Python wrapping so that the modules are usable from pvpython / python3 through vtkmodules.
  find_package(Python3 COMPONENTS Interpreter Development)
  if (TARGET VTK::WrappingPythonCore AND Python3_FOUND)
    vtk_module_wrap_python(
      MODULES TetSpan::Filters TetSpan::Renderers TetSpan::Representations
      TARGET TetSpan::Python
      WRAPPED_MODULES tetspan_wrapped_modules
      PYTHON_PACKAGE "tetspan"
      MODULE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/python3/site-packages"
      LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
      BUILD_STATIC OFF
      INSTALL_HEADERS OFF)
    set(TETSPAN_PYTHON_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/site-packages")
    file(WRITE "${TETSPAN_PYTHON_DIR}/tetspan/__init__.py"
      "\"\"\"TetSpan VTK modules (Python wrapping).\"\"\"\n")
  endif ()

  add_subdirectory(Tools)
  add_subdirectory(Examples)
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
