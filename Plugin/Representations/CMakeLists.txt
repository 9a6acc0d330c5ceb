# ParaView representation that renders unstructured grids with vtkTetSpanVolumeMapper.
vtk_module_add_module(TetSpan::Representations
  CLASSES vtkTetSpanVolumeRepresentation
  SOURCES TetSpanCutCells.cxx
  PRIVATE_HEADERS TetSpanCutCells.h)
