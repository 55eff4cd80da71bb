// Non-maximum suppression in 3D: of detections whose boxes overlap by more than a threshold
// (rotated 3D intersection over union, geometry/oriented_box.h), only the highest-scoring one is
// kept.  3D rather than image-plane NMS keeps objects that are behind each other (paper, III).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/detection.h"

namespace pcl_vote3deep {

/// What two boxes' overlap is measured on.
enum class NmsOverlap {
  k3d,   ///< rotated 3D IoU (the paper's)
  kBev,  ///< rotated bird's-eye-view IoU
};

/// Greedy NMS per class: detections sorted by descending score (ties: lower bin, then lower
/// box centre x, y, z, so the result does not depend on input order); a detection is dropped if
/// it overlaps a kept one of the same class by more than `overlap_threshold`.  Returns the kept
/// detections in descending score order.  max_kept > 0 stops after that many per class.
std::vector<Detection> nonMaximumSuppression(std::vector<Detection> detections,
                                             double overlap_threshold,
                                             NmsOverlap overlap = NmsOverlap::k3d,
                                             int max_kept = 0);
/// The same with a threshold per class: `overlap_thresholds[class]`, `default_threshold` for a
/// class not in the map.
std::vector<Detection> nonMaximumSuppression(
    std::vector<Detection> detections, const std::map<std::string, double>& overlap_thresholds,
    double default_threshold, NmsOverlap overlap = NmsOverlap::k3d, int max_kept = 0);

}  // namespace pcl_vote3deep
