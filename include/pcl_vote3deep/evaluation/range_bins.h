// Range bins: the KITTI evaluation broken down by distance from the sensor, as the Waymo Open
// Dataset metrics break theirs down by range.  Every object -- ground truth and detection alike
// -- falls into the bin of its own box centre's distance, and each bin is evaluated as a set of
// frames holding only its objects (Waymo's RANGE breakdown: matching happens within a bin, so a
// detection at 19.9 m of a car labelled at 20.1 m is a false positive of 0-20 m and the car a
// miss of 20-40 m).  DontCare regions are image areas without a distance: they stay in every bin.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

namespace pcl_vote3deep {

/// The LiDAR's origin in KITTI's rectified camera frame (x right, z forward), metres: the
/// Velodyne sits 0.27 m behind camera 0 (Tr_velo_to_cam of the frames in data/; the drives
/// differ by under 0.07 m).  The height offset is left out: ranges are measured on the ground
/// plane.
constexpr double kKittiLidarOriginX = 0.0;
constexpr double kKittiLidarOriginZ = -0.27;

/// A half-open range interval [min_m, max_m) in metres.
struct KittiRangeBin {
  double min_m = 0.0;
  double max_m = std::numeric_limits<double>::infinity();
  /// "0-20", "20-40", "40+": the JSON key and the tables' row label.
  std::string key() const;
  bool contains(double range_m) const { return range_m >= min_m && range_m < max_m; }
};

/// The bins of the reports: 0-20, 20-40 and 40+ m.
std::vector<KittiRangeBin> kittiDefaultRangeBins();

/// Ground-plane distance (m) of a label's or result's 3D box centre from the LiDAR
/// (kKittiLidarOrigin*): the box's bird's-eye-view position, so height plays no part.
double kittiObjectRange(const KittiObject& object);

/// The frames with only the objects of the bin (and every DontCare region), ids and order kept.
std::vector<FrameLabels> selectRangeBin(const std::vector<FrameLabels>& frames,
                                        const KittiRangeBin& bin);

/// One bin's evaluation: every metric, class and difficulty of KittiEvaluator::evaluate on the
/// bin's objects.
struct KittiRangeEvaluation {
  KittiRangeBin bin;
  KittiEvaluationResult result;
};

/// evaluator.evaluate() on each bin's ground truth and results (selectRangeBin), in bins' order.
/// Throws std::invalid_argument for an empty or overlapping bin (min_m >= max_m, or a bin
/// starting before the previous one ends) and like evaluate() for mismatched frames.
std::vector<KittiRangeEvaluation> evaluateByRange(const KittiEvaluator& evaluator,
                                                  const std::vector<FrameLabels>& ground_truth,
                                                  const std::vector<FrameLabels>& results,
                                                  const std::vector<KittiRangeBin>& bins);

}  // namespace pcl_vote3deep
