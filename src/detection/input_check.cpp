#include "pcl_vote3deep/detection/input_check.h"

#include <cmath>
#include <stdexcept>

#include "pcl_vote3deep/common/number_text.h"
#include "pcl_vote3deep/common/order_statistics.h"

namespace pcl_vote3deep {

InputCheck checkInput(const pcl::PointCloud<pcl::PointXYZI>& cloud, const pcl::Indices* indices,
                      const Eigen::Vector3f& crop_min, const Eigen::Vector3f& crop_max) {
  InputCheck c;
  c.crop_min = crop_min;
  c.crop_max = crop_max;
  c.expected_ground_z = crop_min.z() + kCropBottomBelowGround;
  std::vector<float> near_z;
  bool first = true;
  c.constant_intensity = true;
  const auto look = [&](const pcl::PointXYZI& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    ++c.points;
    if ((p.getVector3fMap().array() >= crop_min.array()).all() &&
        (p.getVector3fMap().array() <= crop_max.array()).all())
      ++c.in_crop;
    if (p.x * p.x + p.y * p.y <= kGroundRadius * kGroundRadius) near_z.push_back(p.z);
    if (first) {
      c.intensity_value = p.intensity;
      first = false;
    } else if (!(p.intensity == c.intensity_value)) {
      c.constant_intensity = false;
    }
  };
  if (indices) {
    for (const auto i : *indices) {
      if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
        throw std::invalid_argument("checkInput: index " + std::to_string(i) +
                                    " is outside the cloud of " + std::to_string(cloud.size()) +
                                    " points");
      look(cloud[static_cast<std::size_t>(i)]);
    }
  } else {
    for (const auto& p : cloud) look(p);
  }
  if (c.points < 2) c.constant_intensity = false;
  if (near_z.size() >= kGroundMinPoints)
    c.ground_z = nearestRankPercentile(std::move(near_z), kGroundPercentile);
  return c;
}

std::vector<InputWarning> inputWarnings(const InputCheck& c) {
  using Kind = InputWarning::Kind;
  std::vector<InputWarning> out;
  if (c.points == 0) return out;
  const std::string conventions =
      " (the sensor frame: x forward, y left, z up, metres; docs/input_conventions.md)";
  if (static_cast<double>(c.in_crop) < kMinCropFraction * static_cast<double>(c.points)) {
    const double pct = 100.0 * static_cast<double>(c.in_crop) / static_cast<double>(c.points);
    out.push_back({Kind::kOutsideCrop,
                   "only " + numberText(std::round(pct)) + " % of the " + std::to_string(c.points) +
                       " points lie inside the crop volume x in [" + numberText(c.crop_min.x()) +
                       ", " + numberText(c.crop_max.x()) + "], y in [" +
                       numberText(c.crop_min.y()) + ", " + numberText(c.crop_max.y()) +
                       "], z in [" + numberText(c.crop_min.z()) + ", " +
                       numberText(c.crop_max.z()) +
                       "] m: is the cloud in the sensor frame, in metres? Transform it, or set the "
                       "volume with --crop=XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX" +
                       conventions});
  }
  if (c.ground_z && std::abs(*c.ground_z - c.expected_ground_z) > kGroundTolerance) {
    const float g = *c.ground_z;
    const auto r = [](float v) { return numberText(std::round(v * 100.0f) / 100.0f); };
    out.push_back({Kind::kGroundHeight,
                   "the ground seems to lie at z = " + r(g) + " m (" +
                       numberText(kGroundPercentile) + "th percentile of z within " +
                       numberText(kGroundRadius) + " m), not near z = " + r(c.expected_ground_z) +
                       " m where the crop volume puts the road (a sensor " +
                       r(-c.expected_ground_z) + " m above it): for a sensor " + r(-g) +
                       " m above the road use --crop=" + numberText(c.crop_min.x()) + "," +
                       numberText(c.crop_min.y()) + "," + r(g - kCropBottomBelowGround) + "," +
                       numberText(c.crop_max.x()) + "," + numberText(c.crop_max.y()) + "," +
                       r(g + (c.crop_max.z() - c.expected_ground_z)) + conventions});
  }
  if (c.constant_intensity)
    out.push_back(
        {Kind::kConstantIntensity,
         "every point has the intensity " + numberText(c.intensity_value) +
             ": a constant field gives the models nothing to go on (other detections than "
             "real reflectances give); check the cloud's intensity field" +
             conventions});
  return out;
}

}  // namespace pcl_vote3deep
