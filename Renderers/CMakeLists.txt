set(classes
  vtkTetSpanVolumeMapper)

vtk_module_add_module(TetSpan::Renderers
  CLASSES ${classes})
vtk_module_link(TetSpan::Renderers PRIVATE TetSpanCore)
