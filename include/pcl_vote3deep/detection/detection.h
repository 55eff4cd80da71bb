// Detection: one scored object the detector found -- class, score, the sensor-frame box and the
// orientation bin it came from.  KITTI result lines are made from it by
// kitti/kitti_results.h.
#pragma once

#include <string>

#include "pcl_vote3deep/geometry/oriented_box.h"

namespace pcl_vote3deep {

struct Detection {
  std::string class_name;  ///< the model's class ("Car", "Pedestrian", "Cyclist", ...)
  float score = 0.0f;      ///< the network's output at the detection cell
  OrientedBox box;         ///< sensor frame: the class's fixed box at the cell, heading of the bin
  int orientation_bin = 0;
};

}  // namespace pcl_vote3deep
