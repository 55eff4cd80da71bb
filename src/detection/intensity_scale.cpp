#include "pcl_vote3deep/detection/intensity_scale.h"

#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/common/number_text.h"

namespace pcl_vote3deep {

bool onIntensityScale(const std::vector<float>& intensities, float full_scale) {
  const double lo = -kIntensityTolerance * full_scale, hi = (1 + kIntensityTolerance) * full_scale;
  std::size_t outside = 0;
  for (const float v : intensities)
    if (v < lo || v > hi) ++outside;  // NaN compares false: not counted
  return static_cast<double>(outside) <=
         kIntensityOutlierFraction * static_cast<double>(intensities.size());
}

std::string intensityRangeText(const std::vector<float>& intensities) {
  bool any = false;
  float lo = 0.0f, hi = 0.0f;
  for (const float v : intensities) {
    if (!std::isfinite(v)) continue;
    lo = any ? std::min(lo, v) : v;
    hi = any ? std::max(hi, v) : v;
    any = true;
  }
  return any ? "[" + numberText(lo) + ", " + numberText(hi) + "]" : "[]";
}

float autoIntensityScale(const std::vector<float>& intensities) {
  for (const float s : kKnownIntensityScales)
    if (onIntensityScale(intensities, s)) return s;
  throw std::runtime_error("intensity range seen " + intensityRangeText(intensities) +
                           " is on none of the scales [0, 1], [0, 255], [0, 65535]: give the "
                           "cloud's full scale explicitly (--intensity-scale S)");
}

float intensityFactor(const std::vector<float>& intensities, float cloud_scale, float model_scale) {
  if (intensities.empty())
    return cloud_scale == kAutoIntensityScale ? 1.0f : model_scale / cloud_scale;
  const float scale =
      cloud_scale == kAutoIntensityScale ? autoIntensityScale(intensities) : cloud_scale;
  if (!onIntensityScale(intensities, scale)) {
    std::string fix;
    for (const float s : kKnownIntensityScales)
      if (onIntensityScale(intensities, s)) {
        fix = numberText(s);
        break;
      }
    throw std::runtime_error(
        "intensity range seen " + intensityRangeText(intensities) + " is not on " +
        (scale == model_scale ? "the models' scale" : "the scale given") + " [0, " +
        numberText(scale) + "]" + (scale == 1.0f ? " (KITTI reflectance)" : "") +
        "; give the cloud's full scale: --intensity-scale " + (fix.empty() ? "S" : fix) +
        " (or auto; library: setIntensityScale(" + (fix.empty() ? "S" : fix) + "))");
  }
  return model_scale / scale;
}

}  // namespace pcl_vote3deep
