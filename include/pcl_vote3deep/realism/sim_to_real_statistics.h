// SimToRealStatistics: what a network trained on simulated frames sees differently in real ones.
// Per full 360-degree frame: occupied 0.2 m cells, points per occupied cell, ground-return
// fraction, share of points beyond 40 m, share of dark returns (reflectance < 0.05),
// reflectance standard deviation; per labelled car at 5-20 m its returns (median); for cars at
// 30-60 m the share of their returns in the top 40 % of the box (the cabin); and for the
// occupied cells above the ground within 40 m the distributions of mean reflectance, c_planar
// and c_linear (VoxelFeatureEstimation, the detector's own features) plus the AUC of a
// logistic-regression classifier told to separate the two sets' cells.  The same code runs on
// both sets, so any two KITTI-layout folders (simulated, hybrid or real) can be compared.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/realism/frame_set_statistics.h"
#include "pcl_vote3deep/simulation/background_ground_plane.h"

namespace pcl_vote3deep {

struct SimToRealParameters {
  float cell_size = kDefaultCellSize;  ///< feature grid cell (m), the detector's
  /// Ground estimator; a point within ground.ground_band (0.20 m) of the RANSAC plane or of the
  /// local ground height (1 m-cell medians of the inliers) is a ground return.
  GroundPlaneParameters ground;
  float far_range = 40.0f;         ///< "far" returns: horizontal range beyond this (m)
  float dark_reflectance = 0.05f;  ///< "dark" returns: reflectance below this
  float cell_max_range = 40.0f;    ///< compared cells: centroid within this horizontal range
  float cell_min_height = 0.3f;    ///< ... and at least this far above the local ground (m)
  int histogram_bins = 10;         ///< equal bins over [0, 1] for the cell-feature histograms
  /// A frame is a full scan when at least this share of its 36 azimuth sectors of 10 deg hold
  /// 20 points or more; other frames (KITTI's camera-view crops) give car counts only.
  float full_scan_min_coverage = 0.75f;
  // Cars: label type, horizontal range of the box centre, occlusion limit; the truncation limit
  // applies to frames that are not full scans only (a camera-view crop cuts truncated cars, a
  // full scan sees them whole).
  std::string car_type = "Car";
  float car_min_range = 5.0f;
  float car_max_range = 20.0f;
  int car_max_occlusion = 1;
  float car_max_truncation = 0.3f;
  /// Fewer returns: not counted (too few to say what the car looks like).
  int car_min_points = 5;
  /// Far cars' cabins: for each Car box in this range window (same occlusion, truncation and
  /// minimum-point rules), the share of its returns above cabin_fraction of the box's height --
  /// windows, pillars, seats, roof: real cabins go dark with range faster than the body below
  /// the belt line (docs/simulation.md, "Car cabins").  The summary takes the mean over cars
  /// (pooling the returns lets the few cars with many points decide; the mean agrees between
  /// the two real sets, the pooled share does not).
  float far_car_min_range = 30.0f;
  float far_car_max_range = 60.0f;
  float cabin_fraction = 0.6f;
  /// Headings: a labelled car (any range, occlusion and truncation) more than this far from
  /// the sensor's axes (degrees, geometry/angle.h axisOffset()) counts as turned -- diagonal
  /// parking, curved roads, turning traffic.
  float car_turned_degrees = 9.0f;
  // Classifier: cells drawn per set (balanced), share used for training, L2 penalty.
  int classifier_cells = 20000;
  float classifier_train_fraction = 0.5f;
  double classifier_l2 = 1e-4;
};

/// One occupied cell above the ground (the classifier's input).
struct CellSample {
  std::array<float, 6> features{};  ///< VoxelFeatureEstimation channels (occupancy first)
  float height = 0;                 ///< centroid above the local ground (m)
  float range = 0;                  ///< centroid's horizontal range (m)
};

/// Counts of one frame.
struct SimToRealFrame {
  bool full_scan = false;
  std::size_t points = 0, cells = 0, ground_points = 0, far_points = 0, dark_points = 0;
  double reflectance_sum = 0, reflectance_sq_sum = 0;
  std::vector<int> car_points;                 ///< returns of each counted car
  std::vector<float> far_car_cabin_shares;     ///< per counted car at far_car_min/max_range
  int cars_labelled = 0, cars_turned = 0;      ///< every car label; those turned (headings)
  std::vector<CellSample> cells_above_ground;  ///< full scans only
};

/// A set of frames, pooled.
struct SimToRealSummary {
  int frames = 0, full_frames = 0;
  double cells_per_frame = 0;
  double points_per_cell = 0;
  double ground_fraction = 0;
  double far_fraction = 0;
  double dark_fraction = 0;
  double reflectance_std = 0;
  double points_per_frame = 0;
  int cars = 0;
  double car_points_median = 0;
  int far_cars = 0;
  double far_car_cabin_share = 0;  ///< mean over the far cars of their cabin share
  int cars_labelled = 0;
  double cars_turned_fraction = 0;  ///< turned cars / labelled cars, all frames
  std::vector<double> mean_reflectance_histogram, planar_histogram, linear_histogram;
  std::vector<CellSample> cells;  ///< every full scan's cells above the ground
};

/// One row of the comparison: relative gap for frame statistics, total variation for
/// histograms, the AUC for the classifier; target = the limit.
struct SimToRealRow {
  std::string quantity;
  std::string kind;  ///< "relative", "tv" or "auc"
  double simulated = 0, real = 0;
  double value = 0;  ///< relative gap (signed; ±infinity where the second side is 0 and the first
                     ///< not), TV distance or AUC
  double target = 0;
  bool within() const;
};

struct SimToRealComparison {
  std::vector<SimToRealRow> rows;
  int classifier_train_cells = 0, classifier_test_cells = 0;
};

class SimToRealStatistics
    : public FrameSetStatistics<SimToRealParameters, SimToRealFrame, SimToRealSummary> {
 public:
  using FrameSetStatistics::FrameSetStatistics;

  /// Statistics of one frame (velodyne frame, reflectance in intensity); labels and calib for
  /// the car counts (an empty label list counts none).
  SimToRealFrame compute(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                         const std::vector<KittiObject>& labels,
                         const KittiCalibration& calib) const override;
  /// True if the cloud covers the full 360 degrees (see full_scan_min_coverage).
  bool isFullScan(const pcl::PointCloud<pcl::PointXYZI>& cloud) const;

  /// Pooled summary: frame statistics over full scans, cars over all frames.
  SimToRealSummary summarize(const std::vector<SimToRealFrame>& frames) const override;

  /// Side-by-side rows (sim against real); seed fixes the classifier's cell draw and split.
  /// Throws std::invalid_argument if either side has no full scan or no cells.
  SimToRealComparison compare(const SimToRealSummary& sim, const SimToRealSummary& real,
                              std::uint64_t seed = 1) const;

  /// AUC of the logistic-regression classifier separating the two cell sets (features: mean
  /// and variance of reflectance, c_linear, c_planar, c_scatter, height, range and their
  /// squares; occupancy is 1 for every cell and carries nothing).  train/test receive the
  /// numbers of cells used.
  double classifierAuc(const std::vector<CellSample>& a, const std::vector<CellSample>& b,
                       std::uint64_t seed, int* train = nullptr, int* test = nullptr) const;
};

/// Markdown table of a comparison (names head the two value columns).
std::string simToRealMarkdownTable(const SimToRealComparison& c, const SimToRealSummary& sim,
                                   const SimToRealSummary& real,
                                   const std::string& sim_name = "simulated",
                                   const std::string& real_name = "real");

}  // namespace pcl_vote3deep
