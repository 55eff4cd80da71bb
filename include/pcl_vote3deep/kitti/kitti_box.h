// KITTI label boxes <-> the sensor-frame OrientedBox, through a frame's calibration: the one
// place where a label's camera-frame geometry (location, dimensions, rotation_y, alpha) meets
// the velodyne-frame box that detection, training and simulation work with.
#pragma once

#include <string>

#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// The velodyne-frame box of a label: bottom centre, dimensions, and the heading of the label's
/// x axis (its length direction) in the velodyne frame, wrapped to [-pi, pi].
OrientedBox sensorBoxFromLabel(const KittiObject& label, const KittiCalibration& calib);

/// A label for a velodyne-frame box: type, dimensions, location, rotation_y and alpha.  The 2D
/// box, truncation and occlusion are left 0 (see KittiCalibration::projectBoxToImage for the
/// image box).  Inverse of sensorBoxFromLabel up to float rounding.
KittiObject labelFromSensorBox(const OrientedBox& box, const std::string& type,
                               const KittiCalibration& calib);

/// KITTI's rotation_y (yaw about the camera y axis) of a velodyne-frame heading.
float rotationYFromSensorYaw(float yaw, const KittiCalibration& calib);

/// KITTI's observation angle alpha = rotation_y - atan2(x, z) of an object at camera-frame
/// location `location`, wrapped to [-pi, pi].
float observationAngle(float rotation_y, const Eigen::Vector3f& location);

}  // namespace pcl_vote3deep
