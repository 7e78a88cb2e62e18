#include <pcl_hierarchical_seg/core/fit_status.h>

namespace hps {

const char*
toString(FitStatus status)
{
  switch (status) {
  case FitStatus::Ok:
    return "ok";
  case FitStatus::TooFewPoints:
    return "too few points";
  case FitStatus::Degenerate:
    return "degenerate";
  case FitStatus::MissingNormals:
    return "missing normals";
  case FitStatus::MissingCurvatures:
    return "missing curvatures";
  }
  return "unknown";
}

} // namespace hps
