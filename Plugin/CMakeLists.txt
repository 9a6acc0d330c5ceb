# The TetSpan ParaView plugin: the filters (Filters menu, category "TetSpan") and the
# "TetSpan Volume" representation of unstructured grids.
paraview_add_plugin(TetSpan
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES
    TetSpan::Filters
    TetSpan::Renderers
    TetSpan::Representations
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${PROJECT_SOURCE_DIR}/Renderers/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representations/vtk.module"
  SERVER_MANAGER_XML
    TetSpanFilters.xml
    TetSpanRepresentations.xml
  # Colours "TetSpan Volume" by a point array like ParaView's own Volume type.
  SOURCES
    vtkTetSpanColorArrayPicker.cxx
    vtkTetSpanColorArrayPicker.h
  EXTRA_INCLUDES
    vtkTetSpanColorArrayPicker.h
  INITIALIZERS
    vtkTetSpanColorArrayPicker::Install)
