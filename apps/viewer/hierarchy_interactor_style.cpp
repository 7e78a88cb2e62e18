#include "hierarchy_interactor_style.h"

#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>

namespace hps_viewer {

vtkStandardNewMacro(HierarchyInteractorStyle);

void
HierarchyInteractorStyle::OnKeyDown()
{
  key_claimed_ = false;
  if (!Interactor || !Interactor->GetKeySym()) {
    Superclass::OnKeyDown();
    return;
  }
  const std::string key = Interactor->GetKeySym();
  // With Alt or Ctrl a key keeps PCL's meaning (Ctrl+s stereo, Alt+f full screen, ...).
  const bool modified = Interactor->GetAltKey() || Interactor->GetControlKey();
  if (!modified && key_handler_ && key_handler_(key)) {
    key_claimed_ = true;
    return;
  }
  if ((key == "h" || key == "H") && !modified && help_handler_)
    help_handler_();
  Superclass::OnKeyDown();
}

void
HierarchyInteractorStyle::OnChar()
{
  // VTK sends the character after the key: a claimed key must not also act as VTK's letter.
  if (key_claimed_)
    return;
  Superclass::OnChar();
}

bool
HierarchyInteractorStyle::wheel(int direction)
{
  if (!Interactor || !wheel_handler_ ||
      !(Interactor->GetControlKey() || Interactor->GetShiftKey()))
    return false;
  wheel_handler_(direction);
  return true;
}

void
HierarchyInteractorStyle::OnMouseWheelForward()
{
  if (!wheel(+1))
    Superclass::OnMouseWheelForward();
}

void
HierarchyInteractorStyle::OnMouseWheelBackward()
{
  if (!wheel(-1))
    Superclass::OnMouseWheelBackward();
}

} // namespace hps_viewer
