// SparseFeatureGrid: a sparse 3D grid of feature vectors -- integer cell coordinates, a
// contiguous row-major N x C float feature matrix and a hash index from coordinate to row.
// It is what VoxelFeatureEstimation produces and what every SparseVotingConvolution layer
// consumes and produces.  Plain C++/Eigen, no PCL types.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "pcl_vote3deep/engine/cell_hash_map.h"

namespace pcl_vote3deep {

/// Integer cell coordinate (x, y, z) in units of the grid's cell size.
struct CellCoord {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const CellCoord& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const CellCoord& o) const { return !(*this == o); }
};

/// Packs a coordinate into 64 bits (21 bits per axis, offset by 2^20): the hash-map key.
/// Valid for |coordinate| < 2^20 cells, i.e. +-200 km at 0.2 m.
inline std::uint64_t packCellCoord(const CellCoord& c) {
  constexpr std::int64_t off = 1 << 20;
  constexpr std::uint64_t mask = (1u << 21) - 1u;
  return ((static_cast<std::uint64_t>(c.x + off) & mask) << 42) |
         ((static_cast<std::uint64_t>(c.y + off) & mask) << 21) |
         (static_cast<std::uint64_t>(c.z + off) & mask);
}
inline CellCoord unpackCellCoord(std::uint64_t k) {
  constexpr std::int64_t off = 1 << 20;
  constexpr std::uint64_t mask = (1u << 21) - 1u;
  return CellCoord{static_cast<std::int32_t>(static_cast<std::int64_t>((k >> 42) & mask) - off),
                   static_cast<std::int32_t>(static_cast<std::int64_t>((k >> 21) & mask) - off),
                   static_cast<std::int32_t>(static_cast<std::int64_t>(k & mask) - off)};
}
/// Largest coordinate magnitude the packing supports.
constexpr std::int32_t kMaxCellCoord = (1 << 20) - 1;

/// The mapping between the sensor frame and a grid's cells, in one place: a sensor point p is
/// rotated about z by yaw, q = R_z(yaw) p, and falls into cell floor(q / cell_size) (the rule of
/// VoxelFeatureEstimation; a test checks both agree on real frames); a cell's centre maps back
/// through R_z(-yaw).  Features, score cells, training crops and boxes all go through it.
/// The paper's cell size, 0.2 m (section V): the default of the grid, the feature filter, model
/// files, the trainer, the realism figures and the apps -- the one home of the number.
constexpr float kDefaultCellSize = 0.2f;

struct GridFrame {
  float cell_size = kDefaultCellSize;
  float yaw = 0.0f;  ///< rad, the rotation applied to the cloud before discretisation

  /// Sensor frame -> grid frame (R_z(yaw) p) and back.
  Eigen::Vector3f toGrid(const Eigen::Vector3f& p) const;
  Eigen::Vector3f toSensor(const Eigen::Vector3f& q) const;
  /// Cell of a grid-frame point, and of a sensor-frame point.
  CellCoord cellOfGridPoint(const Eigen::Vector3f& q) const;
  CellCoord cellOf(const Eigen::Vector3f& p) const { return cellOfGridPoint(toGrid(p)); }
  /// Centre of a cell in the grid frame, and in the sensor frame.
  Eigen::Vector3f cellCenterInGrid(const CellCoord& c) const;
  Eigen::Vector3f cellCenter(const CellCoord& c) const { return toSensor(cellCenterInGrid(c)); }
};

/// A sparse grid of C-channel feature vectors.  Rows are stored in insertion order; the row of a
/// coordinate is found in O(1) through the hash index.  Cell (i, j, k) spans
/// [i*s, (i+1)*s) x [j*s, (j+1)*s) x [k*s, (k+1)*s) in the grid frame, s = cellSize().
class SparseFeatureGrid {
 public:
  using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  SparseFeatureGrid() = default;
  explicit SparseFeatureGrid(int channels, float cell_size = kDefaultCellSize)
      : channels_(channels), cell_size_(cell_size) {
    if (channels < 0) throw std::invalid_argument("SparseFeatureGrid: negative channel count");
  }
  SparseFeatureGrid(const SparseFeatureGrid& o);
  SparseFeatureGrid(SparseFeatureGrid&& o) noexcept;
  SparseFeatureGrid& operator=(const SparseFeatureGrid& o);
  SparseFeatureGrid& operator=(SparseFeatureGrid&& o) noexcept;

  int channels() const { return channels_; }
  std::size_t size() const { return coords_.size(); }
  bool empty() const { return coords_.empty(); }

  float cellSize() const { return cell_size_; }
  void setCellSize(float s) { cell_size_ = s; }
  /// Yaw (rad, about the sensor z axis) the cloud was rotated by before discretisation.
  float yaw() const { return yaw_; }
  void setYaw(float y) { yaw_ = y; }
  /// The grid's sensor <-> cell mapping (cell size and yaw).
  GridFrame frame() const { return GridFrame{cell_size_, yaw_}; }
  /// Centre of cell c in the sensor frame (through the grid's yaw).
  Eigen::Vector3f cellCenter(const CellCoord& c) const { return frame().cellCenter(c); }
  /// Cell of the sensor-frame point p.
  CellCoord cellOf(const Eigen::Vector3f& p) const { return frame().cellOf(p); }

  /// Removes all cells and sets the channel count.
  void reset(int channels) {
    if (channels < 0) throw std::invalid_argument("SparseFeatureGrid: negative channel count");
    channels_ = channels;
    coords_.clear();
    features_.resize(0, channels);
    index_.clear();
    index_valid_.store(true, std::memory_order_release);
  }
  void reserve(std::size_t n) {
    coords_.reserve(n);
    index_.reserve(n);
  }

  /// Adds a cell with zero features; returns its row.  Throws if the cell exists already or the
  /// coordinate is out of range.  Grows the feature matrix geometrically (amortised O(C)).
  std::size_t addCell(const CellCoord& c);
  /// Row of cell c, or -1 if the cell is not occupied.
  std::int64_t find(const CellCoord& c) const { return index().find(packCellCoord(c)); }
  bool contains(const CellCoord& c) const { return find(c) >= 0; }

  const CellCoord& coord(std::size_t row) const { return coords_[row]; }
  const std::vector<CellCoord>& coords() const { return coords_; }

  /// Pointer to the C features of a row (contiguous).
  float* row(std::size_t r) { return features_.data() + r * static_cast<std::size_t>(channels_); }
  const float* row(std::size_t r) const {
    return features_.data() + r * static_cast<std::size_t>(channels_);
  }
  /// The N x C feature matrix (only the first size() rows are valid; see features()).
  Eigen::Map<FeatureMatrix> features() {
    return Eigen::Map<FeatureMatrix>(features_.data(), static_cast<Eigen::Index>(size()),
                                     channels_);
  }
  Eigen::Map<const FeatureMatrix> features() const {
    return Eigen::Map<const FeatureMatrix>(features_.data(), static_cast<Eigen::Index>(size()),
                                           channels_);
  }

  /// Replaces the whole content at once (coordinates must be unique): the fast path for
  /// producers that know all cells up front.  features must be coords.size() x channels.
  void assign(std::vector<CellCoord> coords, FeatureMatrix features);
  /// Like assign(), for producers that guarantee unique, in-range coordinates (the voting
  /// layers): the hash index is built lazily, on the first find()/contains()/index() call
  /// (thread-safe), so a layer's output that is only fed to the next layer never pays for it.
  void assignUnique(std::vector<CellCoord> coords, FeatureMatrix features);

  /// Bounding box of the occupied cells (inclusive).  Throws on an empty grid.
  void bounds(CellCoord& min_c, CellCoord& max_c) const;

  /// Hash index (coordinate key -> row), exposed for engines that probe it directly.
  const CellHashMap& index() const {
    if (!index_valid_.load(std::memory_order_acquire)) buildIndex();
    return index_;
  }

 private:
  int channels_ = 0;
  float cell_size_ = kDefaultCellSize;
  float yaw_ = 0.0f;
  std::vector<CellCoord> coords_;
  void buildIndex() const;

  FeatureMatrix features_;  // capacity rows >= size()
  mutable CellHashMap index_;
  mutable std::atomic<bool> index_valid_{true};  // false after assignUnique() until first use
  mutable std::mutex index_mutex_;               // guards the lazy index build of this grid only
};

}  // namespace pcl_vote3deep
