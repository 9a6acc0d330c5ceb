// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTetSpanColorArrayPicker.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkNew.h"
#include "vtkSMArrayListDomain.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxyManager.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkWeakPointer.h"

#include <cstring>

namespace
{
constexpr const char* TetSpanVolumeType = "TetSpan Volume";

vtkTetSpanColorArrayPicker::PickCallback PickedCallback = nullptr;

void OnPropertyModified(vtkObject*, unsigned long, void*, void* callData)
{
  auto* info = static_cast<vtkSMProxyManager::ModifiedPropertyInformation*>(callData);
  if (!info || !info->PropertyName || std::strcmp(info->PropertyName, "Representation") != 0)
  {
    return;
  }
  vtkSMProxy* repr = info->Proxy;
  vtkSMSessionProxyManager* pxm = repr ? repr->GetSessionProxyManager() : nullptr;
  if (pxm && pxm->GetInLoadXMLState())
  {
    return;
  }
  if (vtkTetSpanColorArrayPicker::PickColorArray(repr) && PickedCallback)
  {
    PickedCallback(repr);
  }
}
}

void vtkTetSpanColorArrayPicker::Install()
{
  // Servers have no proxy manager; creating one there would be wrong.
  if (!vtkSMProxyManager::IsInitialized())
  {
    return;
  }
  // The plugin can be loaded more than once; observe each proxy manager only once.
  static vtkWeakPointer<vtkSMProxyManager> observed;
  vtkSMProxyManager* pm = vtkSMProxyManager::GetProxyManager();
  if (observed == pm)
  {
    return;
  }
  observed = pm;
  vtkNew<vtkCallbackCommand> command;
  command->SetCallback(&OnPropertyModified);
  pm->AddObserver(vtkCommand::PropertyModifiedEvent, command);
}

void vtkTetSpanColorArrayPicker::SetPickCallback(PickCallback callback)
{
  PickedCallback = callback;
}

bool vtkTetSpanColorArrayPicker::PickColorArray(vtkSMProxy* proxy)
{
  auto* repr = vtkSMPVRepresentationProxy::SafeDownCast(proxy);
  vtkSMProperty* representation = repr ? repr->GetProperty("Representation") : nullptr;
  vtkSMProperty* colorArrayName = repr ? repr->GetProperty("ColorArrayName") : nullptr;
  if (!representation || !colorArrayName)
  {
    return false;
  }
  const char* type = vtkSMPropertyHelper(representation).GetAsString();
  if (!type || std::strcmp(type, TetSpanVolumeType) != 0 || repr->GetUsingScalarColoring())
  {
    return false;
  }
  auto* arrays = colorArrayName->FindDomain<vtkSMArrayListDomain>();
  if (!arrays || arrays->GetNumberOfStrings() == 0)
  {
    return false;
  }
  // Point arrays first: the mapper interpolates point scalars (cell scalars are constant per tet).
  unsigned int index = 0;
  for (unsigned int i = 0; i < arrays->GetNumberOfStrings(); ++i)
  {
    if (arrays->GetFieldAssociation(i) == vtkDataObject::POINT)
    {
      index = i;
      break;
    }
  }
  if (!repr->SetScalarColoring(arrays->GetString(index), arrays->GetFieldAssociation(index)))
  {
    return false;
  }
  // As if the user had picked the array in the GUI: the transfer functions cover its range.
  repr->RescaleTransferFunctionToDataRange(true);
  return true;
}
