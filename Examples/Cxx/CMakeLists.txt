# C++ example: plain VTK with the TetSpan modules (built with the project).
add_executable(TetSpanPlot3DRender TetSpanPlot3DRender.cxx)
target_link_libraries(TetSpanPlot3DRender PRIVATE
  TetSpan::Filters TetSpan::Renderers
  VTK::CommonCore VTK::CommonDataModel VTK::IOParallel VTK::IOImage VTK::RenderingCore
  VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS TetSpanPlot3DRender MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
