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

# The enumerations of the algorithm and sampling-mode properties, their help and the values the
# XML refers to come from the core's vocabulary table, so that ParaView's labels and values are
# the core's (the mapper's SetAlgorithm(int) takes tetspan::Algorithm values).
set(tetspan_types_header "${PROJECT_SOURCE_DIR}/Renderers/Core/include/TetSpanTypes.h")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${tetspan_types_header}")

# Sets <prefix>_ENTRIES (the <Entry> lines), <prefix>_HELP (one "Label: help." line per entry)
# and <prefix>_<Identifier> (each value) from the X(Identifier, value, "key", "label", "help")
# lines of the header's macros.
function (tetspan_vocabulary_xml prefix)
  file(READ "${tetspan_types_header}" content)
  # One list element per line: keep list syntax out of the text, drop the continuations.
  string(REPLACE ";" "TETSPAN_SEMICOLON" content "${content}")
  string(REPLACE "[" "TETSPAN_LBRACKET" content "${content}")
  string(REPLACE "]" "TETSPAN_RBRACKET" content "${content}")
  string(REGEX REPLACE "[ \t]*\\\\\n" "\n" content "${content}")
  string(REPLACE "\n" ";" lines "${content}")
  set(entries "")
  set(help "")
  set(section "")
  foreach (line IN LISTS lines)
    if (line MATCHES "^#define (TETSPAN_[A-Z_]+)\\(X\\)")
      set(section "${CMAKE_MATCH_1}")
      continue ()
    elseif (NOT line MATCHES "^ *X\\(")
      set(section "") # the macro ended
      continue ()
    elseif (NOT section IN_LIST ARGN)
      continue ()
    endif ()
    if (NOT line MATCHES
        "^ *X\\(([A-Za-z0-9_]+), *([0-9]+), *\"([^\"]*)\", *\"([^\"]*)\", *\"([^\"]*)\"\\)$")
      message(FATAL_ERROR "${tetspan_types_header}: cannot read the ${section} entry: ${line}")
    endif ()
    set(value "${CMAKE_MATCH_2}")
    set(label "${CMAKE_MATCH_4}")
    set(text "${CMAKE_MATCH_5}")
    set("${prefix}_${CMAKE_MATCH_1}" "${value}" PARENT_SCOPE)
    foreach (var IN ITEMS label text)
      string(REPLACE "TETSPAN_SEMICOLON" ";" ${var} "${${var}}")
      string(REPLACE "TETSPAN_LBRACKET" "[" ${var} "${${var}}")
      string(REPLACE "TETSPAN_RBRACKET" "]" ${var} "${${var}}")
      string(REPLACE "&" "&amp;" ${var} "${${var}}")
      string(REPLACE "<" "&lt;" ${var} "${${var}}")
      string(REPLACE ">" "&gt;" ${var} "${${var}}")
      string(REPLACE "\"" "&quot;" ${var} "${${var}}")
    endforeach ()
    string(APPEND entries "          <Entry value=\"${value}\" text=\"${label}\"/>\n")
    string(APPEND help "          ${label}: ${text}.\n")
  endforeach ()
  if (entries STREQUAL "")
    message(FATAL_ERROR "${tetspan_types_header}: no entries in ${ARGN}")
  endif ()
  # configure_file inserts the value as it is; the last newline is the template's.
  string(REGEX REPLACE "\n$" "" entries "${entries}")
  string(REGEX REPLACE "\n$" "" help "${help}")
  set("${prefix}_ENTRIES" "${entries}" PARENT_SCOPE)
  set("${prefix}_HELP" "${help}" PARENT_SCOPE)
endfunction ()

tetspan_vocabulary_xml(TETSPAN_ALGORITHM TETSPAN_FRAME_ALGORITHMS TETSPAN_AUTO_ALGORITHM)
tetspan_vocabulary_xml(TETSPAN_SAMPLING TETSPAN_SAMPLING_MODES)
configure_file(TetSpanRepresentations.xml.in
  "${CMAKE_CURRENT_BINARY_DIR}/TetSpanRepresentations.xml" @ONLY)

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
    "${CMAKE_CURRENT_BINARY_DIR}/TetSpanRepresentations.xml"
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
