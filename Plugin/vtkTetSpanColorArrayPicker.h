// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTetSpanColorArrayPicker
 * @brief Colours a representation by its first point array when it switches to "TetSpan Volume".
 *
 * ParaView 5.11 picks a colouring array automatically only for the representation types whose
 * names vtkSMPVRepresentationProxy::SetRepresentationType hard-codes ("Volume", "Slice",
 * "NVIDIA IndeX"); a plugin type cannot join that list and there is no XML hint for it. The
 * plugin initializer Install() therefore observes the client's proxy manager, which relays the
 * PropertyModifiedEvent of every registered proxy, and when a representation's "Representation"
 * property becomes "TetSpan Volume" while it is not colouring by an array, applies the same rule
 * as ParaView's Volume: the first point array of the ColorArrayName domain (else its first
 * array), then the transfer functions rescaled to the data range. This covers pvpython
 * (SetRepresentationType or assigning Representation) and the GUI's representation combo box
 * alike. Loading a state file is left alone: the state carries its own colouring.
 *
 * After such a pick the observer calls the callback set with SetPickCallback(), if any: the GUI's
 * vtkTetSpanScalarBarAutoStart uses it to show the colour legend as ParaView's representation
 * combo box does for Volume. pvpython sets none, so there the pick is all that happens.
 */
#ifndef vtkTetSpanColorArrayPicker_h
#define vtkTetSpanColorArrayPicker_h

class vtkSMProxy;

class vtkTetSpanColorArrayPicker
{
public:
  /// The plugin initializer: installs the observer on the proxy manager of a client process
  /// (pvpython, pvbatch, the GUI); does nothing on servers or when already installed.
  static void Install();

  /// Colours `repr` by its first point array (ParaView's Volume rule) if it shows
  /// "TetSpan Volume" without scalar colouring. Returns true when it set a colouring.
  static bool PickColorArray(vtkSMProxy* repr);

  /// Called with the representation after the observer picked its colouring array.
  using PickCallback = void (*)(vtkSMProxy* repr);

  /// Sets (or, with nullptr, clears) the callback run after each automatic pick.
  static void SetPickCallback(PickCallback callback);

private:
  vtkTetSpanColorArrayPicker() = delete;
};

#endif
