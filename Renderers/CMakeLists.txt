set(classes
  vtkTetSpanVolumeMapper)

# Plain C++ bridge to the core (shared by the mapper and the command-line tools; not wrapped).
set(sources
  TetSpanImageDisplay.cxx
  TetSpanVTKBridge.cxx
  TetSpanVTKTransferFunction.cxx)
set(headers TetSpanVTKBridge.h)
set(private_headers TetSpanImageDisplay.h)

vtk_module_add_module(TetSpan::Renderers
  CLASSES ${classes}
  SOURCES ${sources}
  NOWRAP_HEADERS ${headers}
  PRIVATE_HEADERS ${private_headers})
vtk_module_link(TetSpan::Renderers PUBLIC TetSpanCore)
