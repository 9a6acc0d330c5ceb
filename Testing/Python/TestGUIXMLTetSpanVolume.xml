<?xml version="1.0" ?>
<!-- ParaView GUI test (pqXMLEventSource playback, as paraview_add_client_tests runs them):
     Filters > Alphabetical > Structured To Tetrahedra, Apply, Solid Color, then "TetSpan
     Volume" in the representation toolbar (no colouring array is chosen: the plugin picks
     Density as ParaView does for Volume; without it the volume would be empty, and the GUI
     auto-start shows the Density legend as the combo box does for Volume under the default
     ScalarBarMode; the baseline has it), SBRC in the Properties panel, a view down -Z; then
     paraview's test driver compares the active view (300x300) with the baseline given by
     test-baseline. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="TetSpanStructuredToTetrahedra" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/variableToolbar/displayColor/Variables" command="activated" arguments="Solid Color" />
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="TetSpan Volume" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/TetSpanAlgorithm/ComboBox" command="activated" arguments="SBRC" />
  <pqevent object="pqClientMainWindow/cameraToolbar/actionNegativeZ" command="activate" arguments="" />
</pqevents>
