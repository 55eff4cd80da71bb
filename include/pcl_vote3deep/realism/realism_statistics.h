// RealismStatistics: the numbers that say whether simulated LiDAR frames look like real ones --
// points per frame, fraction of ground returns (RANSAC ground plane, the same estimator for both),
// reflectance histogram and mean, and points per labelled object at a given range -- computed the
// same way on real and simulated KITTI frames, summarised over a set of frames and compared side
// by side with a relative tolerance (a markdown table for docs/simulation.md).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <string>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/realism/frame_set_statistics.h"
#include "pcl_vote3deep/simulation/background_ground_plane.h"

namespace pcl_vote3deep {

struct RealismParameters {
  int reflectance_bins = 10;        ///< equal bins over [0, 1]
  GroundPlaneParameters ground;     ///< ground estimator (ground_band decides "ground return")
  std::string object_type = "Car";  ///< label type whose points per object are counted
  float object_min_range = 10.0f;   ///< range window of those objects (m, sensor to box centre)
  float object_max_range = 20.0f;
  int object_max_occlusion = 0;        ///< KITTI occlusion level 0 only (fully visible objects)
  float object_max_truncation = 0.3f;  ///< mostly inside the image
  /// Objects with fewer returns are not counted: too few to describe the object (the
  /// simulator labels objects down to LabelingParameters::min_points, as KITTI's annotators
  /// do), and in the camera-cropped sample frames a labelled car can lose all its points to the
  /// crop.
  int object_min_points = 5;
  float box_margin = 0.1f;  ///< box grown by this in length and width (m)
  /// Points closer than this to the box bottom are ground, not object (m).
  float bottom_clearance = 0.2f;
  float reference_range = 15.0f;  ///< range-normalised counts: points * (range / this)^2
};

/// One labelled object's point count.
struct ObjectPointCount {
  std::string type;
  float range = 0;  ///< sensor to box centre, horizontal (m)
  int points = 0;   ///< returns inside the box (above the bottom clearance)
  int occlusion = 0;
};

/// Statistics of one frame.
struct FrameStatistics {
  std::size_t points = 0;
  std::size_t ground_points = 0;
  double ground_fraction = 0;
  std::vector<double> reflectance_histogram;  ///< normalised to sum 1
  double mean_reflectance = 0;
  std::vector<ObjectPointCount> objects;  ///< labelled objects of the type, in the range window
};

/// Statistics of a set of frames.
struct RealismSummary {
  int frames = 0;
  double points_per_frame = 0;
  double ground_fraction = 0;                 ///< pooled over all points
  std::vector<double> reflectance_histogram;  ///< pooled, normalised
  double mean_reflectance = 0;
  int objects = 0;                          ///< objects counted in the range window
  double points_per_object = 0;             ///< mean returns per object
  double points_per_object_normalised = 0;  ///< mean of points * (range / reference)^2
  double object_mean_range = 0;
  double reference_range = 15.0;  ///< of the normalised count
};

/// One row of the side-by-side comparison.
struct RealismRow {
  std::string quantity;
  double real = 0;
  double simulated = 0;
  /// |sim - real| / real, or for the histogram row the total-variation distance.
  double difference = 0;
  double tolerance = 0.25;
  /// Shown for context, not compared (the raw points per object depend on the ranges of the
  /// few objects in the window; the range-normalised row is the comparison).
  bool informational = false;
  bool within() const { return informational || difference <= tolerance; }
};

class RealismStatistics
    : public FrameSetStatistics<RealismParameters, FrameStatistics, RealismSummary> {
 public:
  using FrameSetStatistics::FrameSetStatistics;

  /// Statistics of one frame (velodyne cloud, reflectance in intensity); labels and calib are
  /// needed for the object counts (pass an empty label list otherwise).
  FrameStatistics compute(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                          const std::vector<KittiObject>& labels,
                          const KittiCalibration& calib) const override;
  /// The object counts of compute(): each label of object_type within the parameters' range,
  /// occlusion and truncation limits with at least object_min_points returns (pointsInBox).
  std::vector<ObjectPointCount> objectCounts(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                             const std::vector<KittiObject>& labels,
                                             const KittiCalibration& calib) const;
  /// Points of the cloud inside a label's 3D box (grown by the margin, above the bottom
  /// clearance).  With heights, also each counted point's height above the box's bottom as a
  /// fraction of the box's height (appended; up to 1 + margin / height).
  int pointsInBox(const pcl::PointCloud<pcl::PointXYZI>& cloud, const KittiObject& label,
                  const KittiCalibration& calib, std::vector<float>* heights = nullptr) const;

  /// Pooled summary of a set of frames.
  RealismSummary summarize(const std::vector<FrameStatistics>& frames) const override;
};

/// Labelled objects of one range bin [min_m, max_m): how many, their returns (median and
/// nearest-rank quartiles) and the share of them KITTI calls occluded (occlusion > 0).
struct ObjectRangeRow {
  float min_m = 0, max_m = 0;  ///< max_m infinite for the last bin
  int objects = 0;
  double median_points = 0;
  int q1_points = 0, q3_points = 0;
  double occluded_share = 0;
};

/// The rows of consecutive bins between `edges` (ascending, the last bin open: edges 0, 20, 40
/// give 0-20, 20-40, 40+).  Throws std::invalid_argument for fewer than one edge or edges not
/// ascending.
std::vector<ObjectRangeRow> objectsByRange(const std::vector<ObjectPointCount>& objects,
                                           const std::vector<float>& edges);

/// A markdown table of the rows (range | objects | returns, median [quartiles] | occluded).
std::string objectsByRangeMarkdownTable(const std::vector<ObjectRangeRow>& rows);

/// Total-variation distance 0.5 * sum |a_i - b_i| of two normalised histograms (0..1).
double histogramDistance(const std::vector<double>& a, const std::vector<double>& b);

/// The side-by-side rows: points per frame, ground fraction, mean reflectance, reflectance
/// histogram (total-variation distance), points per object range-normalised (compared) and raw
/// (informational).
std::vector<RealismRow> compareRealism(const RealismSummary& real, const RealismSummary& sim,
                                       double tolerance = 0.25);

/// A markdown table of the rows (plus both reflectance histograms); sim_name heads the second
/// column ("simulated", "hybrid").
std::string realismMarkdownTable(const std::vector<RealismRow>& rows, const RealismSummary& real,
                                 const RealismSummary& sim,
                                 const std::string& sim_name = "simulated");

}  // namespace pcl_vote3deep
