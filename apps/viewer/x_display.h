#pragma once
/// \file x_display.h
/// \brief Whether a window can be opened: Debian's VTK renders through X only (no EGL or
/// OSMesa), and aborts the process when it cannot reach the X server.

#include <string>

namespace hps_viewer {

/// True when the X display of $DISPLAY answers; otherwise false, with `why` saying what is
/// missing ("DISPLAY is not set", "cannot open the X display ':5'").
bool
xDisplayAvailable(std::string& why);

} // namespace hps_viewer
