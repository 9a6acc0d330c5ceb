paraview_add_plugin(TetSpan
  VERSION "${PROJECT_VERSION}"
  MODULES TetSpan::Filters TetSpan::Renderers
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${PROJECT_SOURCE_DIR}/Renderers/vtk.module"
  SERVER_MANAGER_XML TetSpanFilters.xml)
