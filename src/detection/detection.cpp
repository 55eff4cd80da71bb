// Detections -> KITTI result lines (see detection.h).
#include "pcl_vote3deep/detection/detection.h"

namespace pcl_vote3deep {

std::vector<KittiObject> toKittiResults(const std::vector<Detection>& detections) {
  std::vector<KittiObject> out;
  out.reserve(detections.size());
  for (const Detection& d : detections)
    if (d.has_camera) out.push_back(d.camera);
  return out;
}

}  // namespace pcl_vote3deep
