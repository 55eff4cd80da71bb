// BevRecallPrecision: recall and precision of one class's detections at one score threshold,
// matched to ground-truth boxes in the bird's-eye view and counted by range -- the figure of the
// real 360° judging scans (SemanticKITTI instances with fitted boxes), where there is no camera
// image for KITTI's image-plane evaluation and every object of the scan is labelled.
//
// Per frame the detections of the class at or above the threshold are taken in falling score
// order; each is matched to the unmatched truth of the class with the highest BEV IoU, if that
// reaches min_overlap.  A match to a counted truth is a true detection and finds it; a match to
// an ignored truth (too few points, or outside KITTI's hard difficulty), or a BEV IoU of at
// least min_overlap with a truth of a neighbouring class (a car detection on a van: KITTI's
// rule), neither counts for nor against it.  Every other detection is false.  A truth counts in
// the range bin of its own box centre, a detection in that of its own (ground-plane distance
// from the sensor at the origin), so a bin's recall and precision are its own objects'.
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/proportion_interval.h"
#include "pcl_vote3deep/evaluation/range_bins.h"
#include "pcl_vote3deep/geometry/oriented_box.h"

namespace pcl_vote3deep {

/// A ground-truth box (sensor frame).
struct BevTruth {
  std::string type;
  OrientedBox box;
  bool counted = true;  ///< false: ignored (neither found nor missed; a match to it is ignored)
};

/// A detection (sensor frame).
struct BevDetection {
  std::string type;
  float score = 0.0f;
  OrientedBox box;
};

struct BevFrame {
  std::vector<BevTruth> truths;
  std::vector<BevDetection> detections;
};

/// The detections of f of class `type` scoring at least `threshold`, as indices into
/// f.detections, highest score first (ties in their order in f): the order in which detections
/// claim truths.
std::vector<std::size_t> rankedDetections(const BevFrame& f, const std::string& type,
                                          float threshold);

struct BevMatchParameters {
  std::string type;                          ///< the class evaluated
  std::vector<std::string> neighbour_types;  ///< classes whose boxes a detection may sit on
  double min_overlap = 0.7;                  ///< BEV IoU of a match
  float threshold = -1.0f;                   ///< detections scored below are not counted
};

/// One range bin's counts.
struct BevRangeCounts {
  KittiRangeBin bin;
  int truths = 0;           ///< counted truths of the class in the bin
  int found = 0;            ///< of them, matched by a detection
  int detections = 0;       ///< detections in the bin that count (true or false)
  int true_detections = 0;  ///< of them, matched to a counted truth
  int ignored_detections = 0;
  ProportionInterval recall(double confidence = 0.9) const {
    return wilsonInterval(found, truths, confidence);
  }
  ProportionInterval precision(double confidence = 0.9) const {
    return wilsonInterval(true_detections, detections, confidence);
  }
};

/// The counts of each bin, in the bins' order, and of all ranges together as the last entry
/// (bin [0, inf)).  Throws std::invalid_argument for a min_overlap outside (0, 1] or no bins.
std::vector<BevRangeCounts> bevRecallPrecisionByRange(const std::vector<BevFrame>& frames,
                                                      const BevMatchParameters& params,
                                                      const std::vector<KittiRangeBin>& bins);

}  // namespace pcl_vote3deep
