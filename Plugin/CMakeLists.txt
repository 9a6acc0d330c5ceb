# In the GUI (ParaView built with Qt) an auto-start shows the colour legend when "TetSpan Volume"
# picks its colouring array, as the representation combo box does for Volume. pqComponents links
# VTK's GUISupportQt, whose imported target needs Qt5::OpenGL (libqt5opengl5-dev on Debian).
set(tetspan_ui_interfaces)
set(tetspan_ui_sources)
if (PARAVIEW_USE_QT AND TARGET ParaView::pqComponents AND TARGET Qt5::OpenGL)
  paraview_plugin_add_auto_start(
    CLASS_NAME vtkTetSpanScalarBarAutoStart
    INTERFACES tetspan_ui_interfaces
    SOURCES tetspan_ui_sources)
  list(APPEND tetspan_ui_sources
    vtkTetSpanScalarBarAutoStart.cxx
    vtkTetSpanScalarBarAutoStart.h)
elseif (PARAVIEW_USE_QT)
  message(STATUS "TetSpan: no pqComponents/Qt5::OpenGL, the GUI legend auto-start is left out")
endif ()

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
    ${tetspan_ui_sources}
  UI_INTERFACES
    ${tetspan_ui_interfaces}
  EXTRA_INCLUDES
    vtkTetSpanColorArrayPicker.h
  INITIALIZERS
    vtkTetSpanColorArrayPicker::Install)
