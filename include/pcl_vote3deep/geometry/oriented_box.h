// OrientedBox: the project's one 3D box -- an upright box in the sensor (velodyne) frame, x
// forward, y left, z up, standing on its bottom face and turned by a yaw about z.  Detections,
// training crops, NMS, simulated objects and (through kitti/kitti_box.h) KITTI labels all use it.
#pragma once

#include <Eigen/Core>

#include "pcl_vote3deep/geometry/overlap_criterion.h"
#include "pcl_vote3deep/geometry/rotated_rectangle.h"

namespace pcl_vote3deep {

struct OrientedBox {
  Eigen::Vector3f bottom_center{0, 0, 0};   ///< centre of the bottom face (sensor x, y, z)
  float length = 0, width = 0, height = 0;  ///< extents along the heading, across it, up (m)
  float yaw = 0;  ///< heading about sensor z (0 = +x forward, counter-clockwise positive)

  /// Centre of the box (half its height above bottom_center).
  Eigen::Vector3f center() const { return bottom_center + Eigen::Vector3f(0, 0, 0.5f * height); }
  /// The box with the given centre (rather than bottom centre).
  static OrientedBox fromCenter(const Eigen::Vector3f& center, float length, float width,
                                float height, float yaw);
  float volume() const { return length * width * height; }
  /// True if the sensor-frame point p lies inside the box (with an optional margin, m).
  bool contains(const Eigen::Vector3f& p, float margin = 0.0f) const;
  /// The 8 corners (columns): 0-3 the bottom face, 4-7 the top face, counter-clockwise seen
  /// from above, starting at (+length/2, +width/2) in the box frame (the order of
  /// KittiCalibration::boxCornersRect, kitti/kitti_calibration.h).
  Eigen::Matrix<float, 3, 8> corners() const;
  /// The ground footprint (x, y plane).
  RotatedRectangle footprint() const;
};

/// Bird's-eye-view overlap: footprint intersection over footprint union (or over a's area).
double bevOverlap(const OrientedBox& a, const OrientedBox& b,
                  OverlapCriterion criterion = OverlapCriterion::kUnion);
/// 3D overlap: footprint intersection times the overlap of the vertical extents, over the union
/// volume (or over a's volume).
double overlap3d(const OrientedBox& a, const OrientedBox& b,
                 OverlapCriterion criterion = OverlapCriterion::kUnion);

}  // namespace pcl_vote3deep
