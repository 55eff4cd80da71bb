// OverlapCriterion and the ratio that turns an intersection into an overlap: shared by image
// boxes, bird's-eye-view footprints and 3D boxes.
#pragma once

#include <algorithm>

namespace pcl_vote3deep {

/// What an overlap is normalised by.
enum class OverlapCriterion {
  kUnion,  ///< intersection / union (IoU)
  kFirst,  ///< intersection / size of the first box (the DontCare test of kitti/kitti_benchmark.h)
};

/// intersection / (size_a + size_b - intersection) or intersection / size_a; 0 when the
/// intersection or the denominator is not positive.
inline double overlapRatio(double intersection, double size_a, double size_b,
                           OverlapCriterion criterion) {
  if (!(intersection > 0)) return 0.0;
  const double denom =
      criterion == OverlapCriterion::kFirst ? size_a : size_a + size_b - intersection;
  if (!(denom > 0)) return 0.0;
  return std::min(1.0, intersection / denom);
}

/// Length of the overlap of the intervals [lo_a, hi_a] and [lo_b, hi_b] (>= 0).
inline double intervalOverlap(double lo_a, double hi_a, double lo_b, double hi_b) {
  return std::max(0.0, std::min(hi_a, hi_b) - std::max(lo_a, lo_b));
}

}  // namespace pcl_vote3deep
