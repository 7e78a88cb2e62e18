// Apart from the rest: Xlib's macros (None, Status, Bool, ...) clash with PCL's and VTK's
// names.
#include "x_display.h"

#include <cstdlib>

#ifdef HPS_VIEWER_HAVE_X11
#include <X11/Xlib.h>
#endif

namespace hps_viewer {

bool
xDisplayAvailable(std::string& why)
{
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0') {
    why = "DISPLAY is not set";
    return false;
  }
#ifdef HPS_VIEWER_HAVE_X11
  Display* display = XOpenDisplay(nullptr);
  if (display == nullptr) {
    why = std::string("cannot open the X display '") + name + "'";
    return false;
  }
  XCloseDisplay(display);
#endif
  return true;
}

} // namespace hps_viewer
