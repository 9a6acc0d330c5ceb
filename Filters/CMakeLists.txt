set(classes
  vtkTetSpanStructuredToTetrahedra
  vtkTetSpanTetrahedralConnectivity)

vtk_module_add_module(TetSpan::Filters
  CLASSES ${classes})
vtk_module_link(TetSpan::Filters PRIVATE TetSpanCore)
