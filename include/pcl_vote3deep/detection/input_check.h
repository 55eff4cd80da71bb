// InputCheck: whether a cloud looks like what the models were trained on, before detecting on
// it -- the checks behind the warnings the apps (and the ROS node) give for a cloud that is
// detected on but probably wrong: most points outside the crop volume (a cloud in another frame,
// e.g. camera axes with z forward), the ground far from where the crop volume puts the road (a
// sensor mounted higher or lower than the crop says), a constant intensity field.  Each gave
// other detections without a word.  The library never prints: inputWarnings gives the texts.
// docs/input_conventions.md says what the detector expects.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pcl_vote3deep {

/// The road lies this far above the crop volume's bottom (the default crop's z from -3 m and
/// a sensor 1.73 m above the road as on the car of kitti/: 1.27 m; docs/input_conventions.md).
constexpr float kCropBottomBelowGround = 1.27f;
/// The ground estimate: this percentile of z of the points within kGroundRadius m
/// (horizontally) of the sensor (the bundled frames: -1.74 m, docs/input_conventions.md).
constexpr double kGroundPercentile = 20.0;
constexpr float kGroundRadius = 20.0f;
/// Fewest points within kGroundRadius for a ground estimate.
constexpr std::size_t kGroundMinPoints = 100;
/// A ground estimate further than this from the expected height is warned about.
constexpr float kGroundTolerance = 0.5f;
/// A cloud with less than this fraction of its points in the crop volume is warned about.
constexpr double kMinCropFraction = 0.5;

/// What checkInput saw.
struct InputCheck {
  std::size_t points = 0;            ///< finite points looked at
  std::size_t in_crop = 0;           ///< of those, inside the crop volume
  std::optional<float> ground_z;     ///< ground estimate (nullopt: too few points near the sensor)
  float expected_ground_z = -1.73f;  ///< where the crop volume puts the road
  bool constant_intensity = false;   ///< every point has the same intensity
  float intensity_value = 0.0f;      ///< that intensity
  Eigen::Vector3f crop_min = Eigen::Vector3f::Zero(), crop_max = Eigen::Vector3f::Zero();
};

/// Checks the finite points of `cloud` (those of `indices` if given) against the crop volume
/// [crop_min, crop_max] (Vote3DeepDetector::getCropBox).  Throws std::invalid_argument for an
/// index outside the cloud.
InputCheck checkInput(const pcl::PointCloud<pcl::PointXYZI>& cloud, const pcl::Indices* indices,
                      const Eigen::Vector3f& crop_min, const Eigen::Vector3f& crop_max);

/// One problem checkInput found.
struct InputWarning {
  enum class Kind { kOutsideCrop, kGroundHeight, kConstantIntensity } kind;
  std::string text;  ///< what was seen and the fix
};

/// One warning per problem found (none for a cloud like kitti/'s), each naming the fix: --crop and
/// docs/input_conventions.md for the frame and the mounting height, the intensity field for a
/// constant one.
std::vector<InputWarning> inputWarnings(const InputCheck& check);

}  // namespace pcl_vote3deep
