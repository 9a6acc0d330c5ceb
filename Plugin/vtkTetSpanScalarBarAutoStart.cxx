// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanScalarBarAutoStart.h"

#include "vtkTetSpanColorArrayPicker.h"

#include "pqApplicationCore.h"
#include "pqDataRepresentation.h"
#include "pqDisplayColorWidget.h"
#include "pqServerManagerModel.h"
#include "pqUndoStack.h"
#include "vtkSMProxy.h"
#include "vtkSMViewProxy.h"

namespace
{
void ShowScalarBar(vtkSMProxy* repr)
{
  pqApplicationCore* core = pqApplicationCore::instance();
  if (!core)
  {
    return;
  }
  // Undo and redo replay the legend's own visibility change; adding one would double it.
  pqUndoStack* undoStack = core->getUndoStack();
  if (undoStack && (undoStack->getInUndo() || undoStack->getInRedo()))
  {
    return;
  }
  auto* display = core->getServerManagerModel()->findItem<pqDataRepresentation*>(repr);
  vtkSMViewProxy* view = display ? display->getViewProxy() : nullptr;
  if (!view)
  {
    return;
  }
  // ParaView's own rule (general setting ScalarBarMode, visible representations only), as the
  // representation combo box applies it for Volume.
  pqDisplayColorWidget::updateScalarBarVisibility(view, repr);
}
}

void vtkTetSpanScalarBarAutoStart::startup()
{
  vtkTetSpanColorArrayPicker::SetPickCallback(&ShowScalarBar);
}

void vtkTetSpanScalarBarAutoStart::shutdown()
{
  vtkTetSpanColorArrayPicker::SetPickCallback(nullptr);
}
