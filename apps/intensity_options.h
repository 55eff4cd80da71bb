// intensity_options.h: the apps' --intensity-scale and --intensity-constant (docs/reliability.md,
// "Intensity"): a cloud's intensity scale for the detector, and what a cloud without an
// intensity field gets.  Header-only, for the apps that detect (vote3deep_detect, _demo).
#pragma once

#include <optional>
#include <string>

#include "app_common.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace pcl_vote3deep {
namespace app {

constexpr const char* kIntensityScaleHelp =
    "full scale S of the clouds' intensities, [0, S]: 1 (KITTI reflectance; strict: a cloud "
    "off it is refused), 255, 65535, 100, or auto (per cloud: an unsigned 8/16-bit field is "
    "255/65535, else largest value in (100, 255] is 255, above it 65535, at most 1 is 1, in "
    "(1, 100] refused as ambiguous; said once per run; docs/input_conventions.md)";
constexpr const char* kIntensityConstantHelp =
    "intensity given to every point of a cloud without an intensity field (on the "
    "--intensity-scale); without it such clouds are refused";

/// --intensity-scale: "auto" (kAutoIntensityScale) or a full scale in [1e-3, 1e6].
inline float parseIntensityScale(const std::string& option, const std::string& text) {
  if (text == "auto") return kAutoIntensityScale;
  return static_cast<float>(parseReal(option, text, 1e-3, 1e6));
}

/// --intensity-constant: nothing if not given, else a value in [0, 1e6].
inline std::optional<float> parseIntensityConstant(const std::string& option,
                                                   const std::string& text) {
  if (text.empty()) return std::nullopt;
  return static_cast<float>(parseReal(option, text, 0.0, 1e6));
}

/// A cloud read without an intensity field gets `constant` at every point; without a constant
/// it is refused (IoError naming the file): the models need intensity, and 0 everywhere gives
/// other detections without a word.
inline void requireIntensity(const std::string& path, const CloudLoadStats& load,
                             pcl::PointCloud<pcl::PointXYZI>& cloud,
                             const std::optional<float>& constant) {
  if (load.has_intensity) return;
  if (!constant)
    throw IoError(path,
                  "has no intensity field, which the models need (fields read as intensity: "
                  "intensity, scalar_intensity, reflectance, remission, i); give "
                  "--intensity-constant C to detect with every point at C");
  for (auto& p : cloud.points) p.intensity = *constant;
}

}  // namespace app
}  // namespace pcl_vote3deep
