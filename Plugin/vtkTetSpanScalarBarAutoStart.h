// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTetSpanScalarBarAutoStart
 * @brief GUI only: shows the colour legend when "TetSpan Volume" picks its colouring array.
 *
 * In the ParaView GUI, choosing "Volume" in the representation combo box while the data is not
 * coloured by an array lets SetRepresentationType pick one and then shows the legend by the
 * general setting (pqDisplayRepresentationWidget calls pqDisplayColorWidget::
 * updateScalarBarVisibility, which hard-codes "Volume"). For "TetSpan Volume" the pick is made by
 * vtkTetSpanColorArrayPicker; this auto-start (paraview_plugin_add_auto_start, built only with
 * PARAVIEW_USE_QT) gives it a callback that applies the same ParaView function to the
 * representation's view, within the combo box's undo set. pvpython never runs auto-starts, so it
 * keeps ParaView's Python behaviour (no legend from SetRepresentationType).
 *
 * Known difference: the picker cannot tell the combo box from a script in the GUI's own Python
 * shell, so there a switch of a Solid Color display to "TetSpan Volume" shows the legend too,
 * where ParaView's Volume shows none.
 */
#ifndef vtkTetSpanScalarBarAutoStart_h
#define vtkTetSpanScalarBarAutoStart_h

class vtkTetSpanScalarBarAutoStart
{
public:
  vtkTetSpanScalarBarAutoStart() = default;
  ~vtkTetSpanScalarBarAutoStart() = default;

  /// Installs the callback on vtkTetSpanColorArrayPicker (the plugin was loaded in the GUI).
  void startup();

  /// Removes it again (the GUI shuts down or unloads the plugin).
  void shutdown();
};

#endif
