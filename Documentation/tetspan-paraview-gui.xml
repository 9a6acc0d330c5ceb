<?xml version="1.0" ?>
<!-- Played by make-gui-screenshot.sh after the GUI test script has set up the view: filters the
     Properties panel to the TetSpan group so that it shows in the screenshot. -->
<pqevents>
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="TetSpan" />
</pqevents>
