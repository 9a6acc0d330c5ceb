set(classes
  vtkTetSpanVolumeMapper)

# Plain C++ bridge to the core (shared by the mapper and the command-line tools; not wrapped).
set(sources
  TetSpanVTKBridge.cxx
  TetSpanVTKTransferFunction.cxx)
set(headers TetSpanVTKBridge.h)

vtk_module_add_module(TetSpan::Renderers
  CLASSES ${classes}
  SOURCES ${sources}
  NOWRAP_HEADERS ${headers})
vtk_module_link(TetSpan::Renderers PUBLIC TetSpanCore)
