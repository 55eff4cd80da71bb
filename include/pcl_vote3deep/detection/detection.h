// Detection: one scored object the detector found -- class, score, the sensor-frame box and the
// orientation bin it came from, and, when the detector has a calibration, its KITTI result line
// (camera-frame box, 2D image box, alpha).
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/io/kitti_label.h"

namespace pcl_vote3deep {

struct Detection {
  std::string class_name;  ///< the model's class ("Car", "Pedestrian", "Cyclist", ...)
  float score = 0.0f;      ///< the network's output at the detection cell
  OrientedBox box;         ///< sensor frame: the class's fixed box at the cell, heading of the bin
  int orientation_bin = 0;
  /// With a calibration: the KITTI result line (16 fields: camera-frame location, dimensions,
  /// rotation_y, alpha, the 2D box the 3D box projects to, score).  has_camera says it is set.
  bool has_camera = false;
  KittiObject camera;
};

/// The KITTI result lines of detections that have a camera box (has_camera).
std::vector<KittiObject> toKittiResults(const std::vector<Detection>& detections);

}  // namespace pcl_vote3deep
