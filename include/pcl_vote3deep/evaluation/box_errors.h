// BoxErrors: how the boxes of found objects differ from their ground truth, and which single
// error keeps each from the benchmark's overlap -- the analysis behind a class whose image-plane
// AP is high but whose bird's-eye-view AP is low (the detections are in the right place, their
// boxes are not).
//
// Matching (bird's-eye view, sensor frame): per frame, the detections of the class at or above
// the threshold in falling score order, each to the unmatched truth of the class with the highest
// BEV IoU if that reaches min_overlap, else to the unmatched truth whose ground-plane centre is
// nearest within max_centre_distance; one detection per truth, as at an operating point.
//
// Errors (detection minus truth): the centre along the sensor's ray through the truth's centre
// (positive: the detection lies farther) and across it (positive: counter-clockwise seen from
// above), length, width, height, bottom, and the heading wrapped to [-90, 90) degrees (a box's
// footprint is the same under a half turn) and to [-180, 180).  For a match below the target
// overlap, each component in turn is given the truth's value in the detection's box
// (withTruthComponent) and the BEV IoU recomputed (geometry's bevOverlap, the overlap of NMS and
// the judging scans): the components that alone would have lifted it to the target.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/bev_recall_precision.h"
#include "pcl_vote3deep/evaluation/range_bins.h"
#include "pcl_vote3deep/geometry/oriented_box.h"

namespace pcl_vote3deep {

/// A part of a box that can be given the truth's value.
enum class BoxComponent {
  kAlongRay,   ///< the centre along the sensor's ray through the truth's centre
  kAcrossRay,  ///< the centre across that ray
  kLength,
  kWidth,
  kHeading,        ///< the yaw (the truth's; the footprint does not see a half turn)
  kCentre,         ///< both centre components
  kFootprintSize,  ///< length and width
};
constexpr std::size_t kBoxComponentCount = 7;
/// The components in the enum's order.
constexpr std::array<BoxComponent, kBoxComponentCount> kBoxComponents = {
    BoxComponent::kAlongRay,     BoxComponent::kAcrossRay, BoxComponent::kLength,
    BoxComponent::kWidth,        BoxComponent::kHeading,   BoxComponent::kCentre,
    BoxComponent::kFootprintSize};

/// "along ray", "across ray", "length", "width", "heading", "centre", "length + width".
std::string boxComponentName(BoxComponent component);

/// The detection's box with the truth's value of `component` (the bottom height and box height
/// always stay the detection's).  Centre components are taken in the frame of the sensor's ray
/// through the truth's centre (sensor at the origin); a truth at the origin has no ray, and
/// along / across then mean sensor x / y.
OrientedBox withTruthComponent(const OrientedBox& detection, const OrientedBox& truth,
                               BoxComponent component);

/// One matched pair.
struct BoxError {
  std::size_t frame = 0, truth = 0, detection = 0;  ///< indices into the frames and their lists
  bool counted = true;                              ///< the truth's BevTruth::counted
  float score = 0.0f;
  double range = 0.0;  ///< the truth's ground-plane distance from the sensor (m)
  double bev_iou = 0.0, iou_3d = 0.0;
  double along_ray = 0.0, across_ray = 0.0;  ///< centre error (m), see the file comment
  double length = 0.0, width = 0.0, height = 0.0, bottom = 0.0;  ///< detection - truth (m)
  double heading_180 = 0.0;  ///< yaw error wrapped to [-90, 90) degrees
  double heading_360 = 0.0;  ///< yaw error wrapped to [-180, 180) degrees
  /// BEV IoU with each component (kBoxComponents' order) taken from the truth.
  std::array<double, kBoxComponentCount> bev_iou_with{};
};

/// The error components of a detection's box against a truth's (every field but the indices,
/// counted and score).
BoxError boxErrorOf(const OrientedBox& truth, const OrientedBox& detection);

struct BoxErrorParameters {
  std::string type = "Car";          ///< the class analysed
  double min_overlap = 0.3;          ///< a match: BEV IoU at least this, in (0, 1] ...
  double max_centre_distance = 2.0;  ///< ... or ground-plane centre distance within this (m, >= 0)
  float threshold = -std::numeric_limits<float>::infinity();  ///< lower scores are left out
};

/// The matched pairs of every frame (frame order, then falling score).  Throws
/// std::invalid_argument for a min_overlap outside (0, 1] or a negative or non-finite
/// max_centre_distance.
std::vector<BoxError> matchBoxErrors(const std::vector<BevFrame>& frames,
                                     const BoxErrorParameters& params);

/// The 10 %, 50 % and 90 % quantiles of one error (interpolated; 0 with no sample).
struct ErrorQuantiles {
  double q10 = 0.0, q50 = 0.0, q90 = 0.0;
  double mean_abs = 0.0;
};
ErrorQuantiles errorQuantiles(std::vector<double> values);

/// One range bin's matches of counted truths.
struct BoxErrorSummary {
  KittiRangeBin bin;
  int truths = 0;        ///< counted truths of the class in the bin (by the truth's range)
  int matched = 0;       ///< of them, matched
  int below_target = 0;  ///< of the matched, BEV IoU below the target
  int half_turned = 0;   ///< of the matched, |heading_360| > 90 degrees
  ErrorQuantiles bev_iou, along_ray, across_ray, length, width, height, bottom, heading_180,
      abs_heading_180;
  /// Of the below_target matches, how many reach the target with that component alone.
  std::array<int, kBoxComponentCount> lifted{};
  /// Of the below_target matches, how many reach it with no single component.
  int lifted_by_none = 0;
};

/// Per bin (in the bins' order) and all ranges as the last entry.  `frames` supplies the truths
/// counted per bin (of params.type).  Throws std::invalid_argument for no bins or a target
/// outside (0, 1].
std::vector<BoxErrorSummary> summariseBoxErrors(const std::vector<BevFrame>& frames,
                                                const std::vector<BoxError>& errors,
                                                const std::string& type,
                                                const std::vector<KittiRangeBin>& bins,
                                                double target = 0.7);

/// Markdown tables of the summaries: the error distributions (10 / 50 / 90 % quantiles) and the
/// counts lifted over the target by each component.
std::string boxErrorTables(const std::vector<BoxErrorSummary>& summaries, double target = 0.7);

/// A markdown table of every matched pair (frame ids by `frame_names`, one per frame).
std::string boxErrorList(const std::vector<BoxError>& errors,
                         const std::vector<std::string>& frame_names);

}  // namespace pcl_vote3deep
