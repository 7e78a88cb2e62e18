#pragma once
/// \file bench_settings.h
/// \brief `--set NAME=VALUE` for the evaluation tools: any parameter of config/default.yaml by
/// its name, through the library's parameter table (io/config.h; link pcl_hierarchical_seg).

#include <pcl_hierarchical_seg/io/config.h>

#include <stdexcept>
#include <string>

namespace hps_bench {

/// Applies one NAME=VALUE setting; throws std::invalid_argument naming what is wrong.
inline void
applySetting(hps::SegmentationParameters& params, const std::string& setting)
{
  const std::size_t eq = setting.find('=');
  if (eq == std::string::npos)
    throw std::invalid_argument("--set wants NAME=VALUE, not '" + setting + "'");
  hps::setParameter(params, setting.substr(0, eq),
                    hps::parameterValueFromText(setting.substr(eq + 1)));
}

} // namespace hps_bench
