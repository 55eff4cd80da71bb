// CropExtractor: the paper's training examples (section IV, V-C) -- crops the size of the
// network's receptive field, cut in the grid of the orientation bin they belong to.  A crop is
// stored as the frame's points around its centre; its feature grid is computed when it is used,
// so positives get a fresh augmentation every epoch: the crop centre moved by less than a cell
// (uniform in +-cell/2 per axis) and the grid turned by less than a bin (uniform in
// +-bin width/2) around the object's own heading.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "pcl_vote3deep/detection/orientation_bins.h"
#include "pcl_vote3deep/engine/paper_models.h"
#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

/// Where an example came from.
enum class ExampleSource : std::uint8_t { kPositive = 0, kRandomNegative = 1, kMinedNegative = 2 };

/// One training crop.
struct TrainingExample {
  int label = 1;  ///< +1 object, -1 background
  ExampleSource source = ExampleSource::kPositive;
  int frame = 0;  ///< index into the TrainingSet's frames
  /// Heading the crop's grid is aligned to: the object's heading modulo the bins' span for a
  /// positive (grid yaw -heading, so the object lies along +x as in its bin's grid), the bin's
  /// heading theta_k for a negative.
  float heading = 0.0f;
  Eigen::Vector3f centre{0, 0, 0};  ///< crop centre, sensor frame (box centre for positives)
  float score = 0.0f;               ///< detector score (mined negatives)
  std::vector<float> points;        ///< x, y, z, intensity of the frame's points near the centre
};

class CropExtractor {
 public:
  /// receptive_field: the network's; box: the class's fixed box.  Throws std::invalid_argument
  /// for a non-positive cell size.
  CropExtractor(float cell_size, const KernelSize& receptive_field, const OrientationBins& bins,
                const ObjectBox& box);

  float cellSize() const { return cell_size_; }
  const KernelSize& receptiveField() const { return rf_; }
  const OrientationBins& bins() const { return bins_; }
  const ObjectBox& box() const { return box_; }

  /// Copies the points of cloud that any augmented grid of a crop at centre can use (a cylinder
  /// around centre covering the receptive field at every yaw, plus a cell).
  TrainingExample cut(const pcl::PointCloud<pcl::PointXYZI>& cloud, const Eigen::Vector3f& centre,
                      float heading, int label, ExampleSource source, int frame) const;

  /// The positives of a frame: one crop per class object with at least min_points points inside
  /// its box (the others are counted in skipped, if given).
  std::vector<TrainingExample> positives(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                         const TrainingFrame& frame, int frame_index,
                                         int min_points, int* skipped = nullptr) const;

  /// count random negatives of a frame: centres at random points of the cloud (inside the
  /// left camera's image when the frame has a calibration, as the detector sees it), a random
  /// bin, the class box there overlapping none of the frame's objects or neutral boxes
  /// (bird's-eye view) and not inside a DontCare region (dont_care_regions.h).
  /// Deterministic in seed.
  std::vector<TrainingExample> randomNegatives(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                               const TrainingFrame& frame, int frame_index,
                                               int count, std::uint64_t seed) const;

  /// The example's feature grid, restricted to the receptive field around its centre cell,
  /// and that cell (where Network::forwardTrainAt scores it).  augmentation_seed drives the
  /// jitter of positives (none for negatives).
  SparseFeatureGrid features(const TrainingExample& example, std::uint64_t augmentation_seed,
                             CellCoord& centre_cell) const;

 private:
  float cell_size_;
  KernelSize rf_;
  OrientationBins bins_;
  ObjectBox box_;
  float radius_, half_height_;
};

/// The points of cloud the detector looks at (Vote3DeepDetector's default crop volume, x, y in
/// [-80, 80] m, z in [-3, 3] m, and the left colour camera's image through calib): training
/// crops are cut from this view so they look like what the detector sees.
pcl::PointCloud<pcl::PointXYZI>::Ptr cameraViewCloud(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                                     const KittiCalibration& calib);

/// Points of cloud inside box (the 'enough points' test for positives).
int pointsInBox(const pcl::PointCloud<pcl::PointXYZI>& cloud, const OrientedBox& box);

/// splitmix64 mixing of a seed and up to three values: the trainer's one source of per-epoch
/// and per-example random seeds (resumable: nothing depends on a generator's history).
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                      std::uint64_t c = 0);

}  // namespace pcl_vote3deep
