#include "pcl_vote3deep/engine/sparse_feature_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>

namespace pcl_vote3deep {

namespace {
void checkRange(const CellCoord& c) {
  if (std::abs(c.x) > kMaxCellCoord || std::abs(c.y) > kMaxCellCoord ||
      std::abs(c.z) > kMaxCellCoord)
    throw std::out_of_range("SparseFeatureGrid: cell coordinate (" + std::to_string(c.x) + ", " +
                            std::to_string(c.y) + ", " + std::to_string(c.z) +
                            ") outside the supported range");
}
}  // namespace

SparseFeatureGrid::SparseFeatureGrid(const SparseFeatureGrid& o)
    : channels_(o.channels_),
      cell_size_(o.cell_size_),
      yaw_(o.yaw_),
      coords_(o.coords_),
      features_(o.features_) {
  o.index();
  index_ = o.index_;
  index_valid_.store(true);
}

SparseFeatureGrid::SparseFeatureGrid(SparseFeatureGrid&& o) noexcept
    : channels_(o.channels_),
      cell_size_(o.cell_size_),
      yaw_(o.yaw_),
      coords_(std::move(o.coords_)),
      features_(std::move(o.features_)),
      index_(std::move(o.index_)) {
  index_valid_.store(o.index_valid_.load());
  o.coords_.clear();
  o.index_ = CellHashMap();
  o.index_valid_.store(true);
}

SparseFeatureGrid& SparseFeatureGrid::operator=(const SparseFeatureGrid& o) {
  if (this != &o) {
    SparseFeatureGrid tmp(o);
    *this = std::move(tmp);
  }
  return *this;
}

SparseFeatureGrid& SparseFeatureGrid::operator=(SparseFeatureGrid&& o) noexcept {
  if (this != &o) {
    channels_ = o.channels_;
    cell_size_ = o.cell_size_;
    yaw_ = o.yaw_;
    coords_ = std::move(o.coords_);
    features_ = std::move(o.features_);
    index_ = std::move(o.index_);
    index_valid_.store(o.index_valid_.load());
    o.coords_.clear();
    o.index_ = CellHashMap();
    o.index_valid_.store(true);
  }
  return *this;
}

void SparseFeatureGrid::buildIndex() const {
  std::lock_guard<std::mutex> lock(index_mutex_);
  if (index_valid_.load(std::memory_order_relaxed)) return;
  index_.clear();
  index_.reserve(coords_.size());
  for (std::size_t r = 0; r < coords_.size(); ++r)
    index_.insert(packCellCoord(coords_[r]), static_cast<std::int64_t>(r));
  index_valid_.store(true, std::memory_order_release);
}

void SparseFeatureGrid::assignUnique(std::vector<CellCoord> coords, FeatureMatrix features) {
  if (static_cast<std::size_t>(features.rows()) != coords.size() || features.cols() != channels_)
    throw std::invalid_argument("SparseFeatureGrid::assignUnique: feature matrix is " +
                                std::to_string(features.rows()) + " x " +
                                std::to_string(features.cols()) + ", expected " +
                                std::to_string(coords.size()) + " x " + std::to_string(channels_));
  coords_ = std::move(coords);
  features_ = std::move(features);
  index_ = CellHashMap();
  index_valid_.store(false, std::memory_order_release);
}

std::size_t SparseFeatureGrid::addCell(const CellCoord& c) {
  checkRange(c);
  index();
  const std::size_t r = coords_.size();
  if (index_.insert(packCellCoord(c), static_cast<std::int64_t>(r)) != static_cast<std::int64_t>(r))
    throw std::invalid_argument("SparseFeatureGrid::addCell: cell already present");
  if (static_cast<Eigen::Index>(r) >= features_.rows()) {
    FeatureMatrix grown(std::max<Eigen::Index>(16, 2 * features_.rows()), channels_);
    if (r > 0)
      grown.topRows(static_cast<Eigen::Index>(r)) = features_.topRows(static_cast<Eigen::Index>(r));
    features_.swap(grown);
  }
  coords_.push_back(c);
  std::fill(row(r), row(r) + channels_, 0.0f);
  return r;
}

void SparseFeatureGrid::assign(std::vector<CellCoord> coords, FeatureMatrix features) {
  if (static_cast<std::size_t>(features.rows()) != coords.size() || features.cols() != channels_)
    throw std::invalid_argument("SparseFeatureGrid::assign: feature matrix is " +
                                std::to_string(features.rows()) + " x " +
                                std::to_string(features.cols()) + ", expected " +
                                std::to_string(coords.size()) + " x " + std::to_string(channels_));
  index_.clear();
  index_valid_.store(true);
  index_.reserve(coords.size());
  for (std::size_t r = 0; r < coords.size(); ++r) {
    checkRange(coords[r]);
    if (index_.insert(packCellCoord(coords[r]), static_cast<std::int64_t>(r)) !=
        static_cast<std::int64_t>(r))
      throw std::invalid_argument("SparseFeatureGrid::assign: duplicate cell coordinate");
  }
  coords_ = std::move(coords);
  features_ = std::move(features);
}

void SparseFeatureGrid::bounds(CellCoord& min_c, CellCoord& max_c) const {
  if (coords_.empty()) throw std::logic_error("SparseFeatureGrid::bounds: empty grid");
  min_c = max_c = coords_.front();
  for (const CellCoord& c : coords_) {
    min_c.x = std::min(min_c.x, c.x);
    min_c.y = std::min(min_c.y, c.y);
    min_c.z = std::min(min_c.z, c.z);
    max_c.x = std::max(max_c.x, c.x);
    max_c.y = std::max(max_c.y, c.y);
    max_c.z = std::max(max_c.z, c.z);
  }
}

}  // namespace pcl_vote3deep

namespace pcl_vote3deep {

// The float rotation VoxelFeatureEstimation applies (and Eigen::AngleAxisf(yaw, UnitZ)).
Eigen::Vector3f GridFrame::toGrid(const Eigen::Vector3f& p) const {
  if (yaw == 0.0f) return p;
  const float c = std::cos(yaw), s = std::sin(yaw);
  return Eigen::Vector3f(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
}

Eigen::Vector3f GridFrame::toSensor(const Eigen::Vector3f& q) const {
  if (yaw == 0.0f) return q;
  const float c = std::cos(yaw), s = std::sin(yaw);
  return Eigen::Vector3f(c * q.x() + s * q.y(), -s * q.x() + c * q.y(), q.z());
}

// floor(v / s) in double, VoxelFeatureEstimation's exact rule.
CellCoord GridFrame::cellOfGridPoint(const Eigen::Vector3f& q) const {
  const double s = static_cast<double>(cell_size);
  auto cell = [s](float v) {
    return static_cast<std::int32_t>(std::floor(static_cast<double>(v) / s));
  };
  return CellCoord{cell(q.x()), cell(q.y()), cell(q.z())};
}

Eigen::Vector3f GridFrame::cellCenterInGrid(const CellCoord& c) const {
  return Eigen::Vector3f((c.x + 0.5f) * cell_size, (c.y + 0.5f) * cell_size,
                         (c.z + 0.5f) * cell_size);
}

}  // namespace pcl_vote3deep
