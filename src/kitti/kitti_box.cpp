// Label boxes <-> sensor-frame boxes (see kitti_box.h).
#include "pcl_vote3deep/kitti/kitti_box.h"

#include <cmath>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

OrientedBox sensorBoxFromLabel(const KittiObject& label, const KittiCalibration& calib) {
  const Eigen::Matrix<double, 3, 8> c = calib.boxCornersVelodyne(label);
  OrientedBox box;
  const Eigen::Vector3d bottom = 0.25 * (c.col(0) + c.col(1) + c.col(2) + c.col(3));
  box.bottom_center = bottom.cast<float>();
  // Corners 0 and 3 are the front ones (KittiCalibration::boxCornersRect's order).
  const Eigen::Vector3d front = 0.5 * (c.col(0) + c.col(3));
  box.yaw =
      wrapAngle(static_cast<float>(std::atan2(front.y() - bottom.y(), front.x() - bottom.x())));
  box.length = label.length;
  box.width = label.width;
  box.height = label.height;
  return box;
}

float rotationYFromSensorYaw(float yaw, const KittiCalibration& calib) {
  // The heading rotated into the rectified camera frame; KITTI's object x axis in camera
  // coordinates is (cos ry, 0, -sin ry).
  const Eigen::Matrix3d R = calib.R0_rect * calib.Tr_velo_to_cam.leftCols<3>();
  const Eigen::Vector3d d = R * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  return wrapAngle(static_cast<float>(std::atan2(-d.z(), d.x())));
}

float observationAngle(float rotation_y, const Eigen::Vector3f& location) {
  return wrapAngle(rotation_y - std::atan2(location.x(), location.z()));
}

KittiObject labelFromSensorBox(const OrientedBox& box, const std::string& type,
                               const KittiCalibration& calib) {
  KittiObject o;
  o.type = type;
  o.height = box.height;
  o.width = box.width;
  o.length = box.length;
  o.location = calib.velodyneToRect(box.bottom_center.cast<double>()).cast<float>();
  o.rotation_y = rotationYFromSensorYaw(box.yaw, calib);
  o.alpha = observationAngle(o.rotation_y, o.location);
  return o;
}

}  // namespace pcl_vote3deep
