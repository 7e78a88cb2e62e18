#pragma once
/// \file hierarchy_interactor_style.h
/// \brief PCLVisualizer's interactor style with the keys and the modified mouse wheel of
/// hps_viewer taken out before PCL and VTK see them.
///
/// PCLVisualizer fires its mouse callback for a wheel turn and zooms anyway, and PCL and VTK
/// give many letters a meaning ('s' surface, 'e' exit, '+'/'-' point size), so the viewer's
/// own bindings live here: a claimed key or a Ctrl/Shift wheel turn goes to the handler only.

#include <pcl/visualization/interactor_style.h>

#include <functional>
#include <string>

namespace hps_viewer {

class HierarchyInteractorStyle : public pcl::visualization::PCLVisualizerInteractorStyle
{
public:
  /// Called with a key's VTK key symbol ("s", "bracketleft", "Prior", ...); returns whether
  /// the key is the viewer's (then PCL and VTK do not see it).
  using KeyHandler = std::function<bool(const std::string& key_sym)>;
  /// Called with +1 (wheel forward, up the tree) or -1 for a wheel turn with Ctrl or Shift
  /// held; a turn without them zooms as usual.
  using WheelHandler = std::function<void(int direction)>;
  /// Called when 'h' prints PCL's key map, before it.
  using HelpHandler = std::function<void()>;

  static HierarchyInteractorStyle*
  New();
  vtkTypeMacro(HierarchyInteractorStyle, pcl::visualization::PCLVisualizerInteractorStyle)

      void setKeyHandler(KeyHandler handler)
  {
    key_handler_ = std::move(handler);
  }
  void
  setWheelHandler(WheelHandler handler)
  {
    wheel_handler_ = std::move(handler);
  }
  void
  setHelpHandler(HelpHandler handler)
  {
    help_handler_ = std::move(handler);
  }

protected:
  void
  OnKeyDown() override;
  void
  OnChar() override;
  void
  OnMouseWheelForward() override;
  void
  OnMouseWheelBackward() override;

private:
  /// Whether the wheel turn was the viewer's.
  bool
  wheel(int direction);

  KeyHandler key_handler_;
  WheelHandler wheel_handler_;
  HelpHandler help_handler_;
  bool key_claimed_ = false; ///< the last OnKeyDown went to the handler: swallow its OnChar
};

} // namespace hps_viewer
