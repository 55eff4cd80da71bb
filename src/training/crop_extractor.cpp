#include "pcl_vote3deep/training/crop_extractor.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/training/dont_care_regions.h"

namespace pcl_vote3deep {

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  return mix(mix(mix(mix(seed) ^ a) ^ b) ^ c);
}

pcl::PointCloud<pcl::PointXYZI>::Ptr cameraViewCloud(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                                     const KittiCalibration& calib) {
  // A non-owning pointer: the filter only reads `cloud` during this call.
  const pcl::PointCloud<pcl::PointXYZI>::ConstPtr shared(&cloud, [](const auto*) {});
  auto near = std::make_shared<pcl::Indices>();
  near->reserve(cloud.size() / 3);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (std::fabs(p.x) > 80.0f || std::fabs(p.y) > 80.0f || std::fabs(p.z) > 3.0f) continue;
    near->push_back(static_cast<pcl::index_t>(i));
  }
  CameraFrustumFilter<pcl::PointXYZI> view;
  view.setCalibration(calib);
  view.setInputCloud(shared);
  view.setIndices(near);
  pcl::Indices in_view;
  view.filter(in_view);
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  out->reserve(in_view.size());
  for (const auto i : in_view) out->push_back(cloud[i]);
  return out;
}

int pointsInBox(const pcl::PointCloud<pcl::PointXYZI>& cloud, const OrientedBox& box) {
  int n = 0;
  for (const auto& p : cloud.points)
    if (box.contains(Eigen::Vector3f(p.x, p.y, p.z))) ++n;
  return n;
}

CropExtractor::CropExtractor(float cell_size, const KernelSize& receptive_field,
                             const OrientationBins& bins, const ObjectBox& box)
    : cell_size_(cell_size), rf_(receptive_field), bins_(bins), box_(box) {
  if (!(cell_size > 0.0f) || !std::isfinite(cell_size))
    throw std::invalid_argument("CropExtractor: cell size must be positive");
  // The window of the centre cell spans (rf/2 + 1) cells each side of the centre (the centre
  // lies anywhere in its cell, and is jittered by up to half a cell).
  const float hx = (rf_.x / 2 + 1.5f) * cell_size, hy = (rf_.y / 2 + 1.5f) * cell_size;
  radius_ = std::sqrt(hx * hx + hy * hy);
  half_height_ = (rf_.z / 2 + 1.5f) * cell_size;
}

TrainingExample CropExtractor::cut(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                   const Eigen::Vector3f& centre, float heading, int label,
                                   ExampleSource source, int frame) const {
  TrainingExample e;
  e.label = label;
  e.source = source;
  e.frame = frame;
  e.heading = heading;
  e.centre = centre;
  const float r2 = radius_ * radius_;
  for (const auto& p : cloud.points) {
    const float dx = p.x - centre.x(), dy = p.y - centre.y(), dz = p.z - centre.z();
    if (dx * dx + dy * dy > r2 || std::fabs(dz) > half_height_) continue;
    e.points.insert(e.points.end(), {p.x, p.y, p.z, p.intensity});
  }
  return e;
}

std::vector<TrainingExample> CropExtractor::positives(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                                      const TrainingFrame& frame, int frame_index,
                                                      int min_points, int* skipped) const {
  std::vector<TrainingExample> out;
  int skip = 0;
  for (const OrientedBox& b : frame.objects) {
    if (pointsInBox(cloud, b) < min_points) {
      ++skip;
      continue;
    }
    // Heading modulo the bins' span: the grid the detector's bin sees the object in.
    const float heading = static_cast<float>(wrapAnglePositive(b.yaw, bins_.span()));
    out.push_back(cut(cloud, b.center(), heading, 1, ExampleSource::kPositive, frame_index));
  }
  if (skipped) *skipped = skip;
  return out;
}

std::vector<TrainingExample> CropExtractor::randomNegatives(
    const pcl::PointCloud<pcl::PointXYZI>& cloud, const TrainingFrame& frame, int frame_index,
    int count, std::uint64_t seed) const {
  std::vector<TrainingExample> out;
  if (count <= 0 || cloud.empty()) return out;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
  std::uniform_int_distribution<int> bin(0, bins_.count() - 1);
  const int max_tries = 100 * count;
  for (int t = 0; t < max_tries && static_cast<int>(out.size()) < count; ++t) {
    const auto& p = cloud[pick(rng)];
    const int k = bin(rng);
    const Eigen::Vector3f c(p.x, p.y, p.z);
    const float heading = static_cast<float>(bins_.heading(k));
    const OrientedBox box =
        OrientedBox::fromCenter(c, box_.length, box_.width, box_.height, heading);
    const auto overlaps = [&box](const OrientedBox& o) { return bevOverlap(box, o) > 0.0; };
    if (std::any_of(frame.objects.begin(), frame.objects.end(), overlaps) ||
        std::any_of(frame.neutral.begin(), frame.neutral.end(), overlaps) ||
        inDontCareRegion(box, frame.calibration, frame.dont_care))
      continue;  // on an object, a neutral one, or where the annotators labelled nothing
    out.push_back(cut(cloud, c, heading, -1, ExampleSource::kRandomNegative, frame_index));
  }
  return out;
}

SparseFeatureGrid CropExtractor::features(const TrainingExample& example,
                                          std::uint64_t augmentation_seed,
                                          CellCoord& centre_cell) const {
  float yaw = -example.heading;
  Eigen::Vector3f centre = example.centre;
  if (example.source == ExampleSource::kPositive) {
    std::mt19937_64 rng(augmentation_seed);
    std::uniform_real_distribution<float> turn(-0.5f * static_cast<float>(bins_.width()),
                                               0.5f * static_cast<float>(bins_.width()));
    std::uniform_real_distribution<float> shift(-0.5f * cell_size_, 0.5f * cell_size_);
    yaw += turn(rng);
    const float sx = shift(rng), sy = shift(rng), sz = shift(rng);
    centre += Eigen::Vector3f(sx, sy, sz);
  }
  const GridFrame gf{cell_size_, yaw};
  centre_cell = gf.cellOf(centre);

  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  const std::size_t n = example.points.size() / 4;
  cloud->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = (*cloud)[i];
    p.x = example.points[4 * i];
    p.y = example.points[4 * i + 1];
    p.z = example.points[4 * i + 2];
    p.intensity = example.points[4 * i + 3];
  }
  SparseFeatureGrid full;
  if (n > 0) {
    VoxelFeatureEstimation<pcl::PointXYZI> vfe;
    vfe.setInputCloud(cloud);
    vfe.setCellSize(cell_size_);
    vfe.setYaw(yaw);
    vfe.computeFeatureGrid(full);
  } else {
    full = SparseFeatureGrid(6, cell_size_);
    full.setYaw(yaw);
  }
  // Only the cells in the receptive field of the centre cell can reach its score.
  const int hx = rf_.x / 2, hy = rf_.y / 2, hz = rf_.z / 2;
  std::vector<CellCoord> coords;
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < full.size(); ++r) {
    const CellCoord& c = full.coord(r);
    if (std::abs(c.x - centre_cell.x) <= hx && std::abs(c.y - centre_cell.y) <= hy &&
        std::abs(c.z - centre_cell.z) <= hz) {
      coords.push_back(c);
      rows.push_back(r);
    }
  }
  SparseFeatureGrid::FeatureMatrix f(static_cast<Eigen::Index>(rows.size()), full.channels());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int ch = 0; ch < full.channels(); ++ch)
      f(static_cast<Eigen::Index>(i), ch) = full.row(rows[i])[ch];
  SparseFeatureGrid grid(full.channels(), cell_size_);
  grid.setYaw(yaw);
  grid.assign(std::move(coords), std::move(f));
  return grid;
}

}  // namespace pcl_vote3deep
