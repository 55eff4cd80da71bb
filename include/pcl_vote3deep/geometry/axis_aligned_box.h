// AxisAlignedBox: a box [min_pt, max_pt] along the sensor axes, faces included -- the crop
// volume of Vote3DeepDetector and of VoxelFeatureEstimation, so that both mean the same by a
// valid box and by a point outside it.
#pragma once

#include <Eigen/Core>

namespace pcl_vote3deep {

struct AxisAlignedBox {
  Eigen::Vector3f min_pt = Eigen::Vector3f::Constant(-1.0f);
  Eigen::Vector3f max_pt = Eigen::Vector3f::Constant(1.0f);

  /// The first axis (0, 1, 2) whose minimum is not <= its maximum (a NaN bound included), or -1
  /// if the box is valid.
  int invalidAxis() const {
    for (int a = 0; a < 3; ++a)
      if (!(min_pt[a] <= max_pt[a])) return a;
    return -1;
  }
  /// The first axis whose minimum is not < its maximum (the box is flat or invalid there), or -1
  /// if the box has a volume.
  int flatAxis() const {
    for (int a = 0; a < 3; ++a)
      if (!(min_pt[a] < max_pt[a])) return a;
    return -1;
  }
  /// Whether the point lies outside the box (points on a face are inside).  A NaN coordinate is
  /// not outside: callers drop non-finite points before.
  bool excludes(float x, float y, float z) const {
    return x < min_pt.x() || y < min_pt.y() || z < min_pt.z() || x > max_pt.x() || y > max_pt.y() ||
           z > max_pt.z();
  }
};

}  // namespace pcl_vote3deep
