// Implementation of pcl_vote3deep::VoxelFeatureEstimation (see ../voxel_feature_estimation.h).
// Included by the library's explicit instantiations, or by user code that defines
// PCL_NO_PRECOMPILE to use other point types.
#pragma once

#include <pcl/common/eigen.h>
#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/type_traits.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "pcl_vote3deep/features/voxel_feature_estimation.h"

namespace pcl_vote3deep {

namespace detail {

/// Number of bits needed to represent v (0 for v = 0).
inline int bitWidth(std::uint64_t v) {
  int b = 0;
  while (v) {
    ++b;
    v >>= 1;
  }
  return b;
}

/// LSD radix sort of 64-bit values on bits [lo, lo + nbits), 11 bits per pass, stable.  Sorts
/// keys in place using tmp as the second buffer (both of keys.size()).
inline void radixSortBits(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp,
                          int lo, int nbits) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t(1) << kDigit;
  const std::size_t n = keys.size();
  if (n < 2 || nbits <= 0) return;
  const int passes = (nbits + kDigit - 1) / kDigit;
  std::vector<std::uint32_t> hist(kBuckets * static_cast<std::size_t>(passes), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t k = keys[i] >> lo;
    for (int p = 0; p < passes; ++p)
      ++hist[static_cast<std::size_t>(p) * kBuckets + ((k >> (p * kDigit)) & (kBuckets - 1))];
  }
  tmp.resize(n);
  std::uint64_t* src = keys.data();
  std::uint64_t* dst = tmp.data();
  for (int p = 0; p < passes; ++p) {
    std::uint32_t* h = hist.data() + static_cast<std::size_t>(p) * kBuckets;
    const int shift = lo + p * kDigit;
    // A pass where every key has the same digit changes nothing.
    if (h[(src[0] >> shift) & (kBuckets - 1)] == n) continue;
    std::uint32_t sum = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      const std::uint32_t c = h[b];
      h[b] = sum;
      sum += c;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t v = src[i];
      dst[h[(v >> shift) & (kBuckets - 1)]++] = v;
    }
    std::swap(src, dst);
  }
  if (src != keys.data()) std::copy(src, src + n, keys.data());
}

}  // namespace detail

template <typename PointT>
void VoxelFeatureEstimation<PointT>::setCellSize(float size) {
  if (!(size > 0.0f) || !std::isfinite(size))
    throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                "::setCellSize] cell size must be positive and finite, got " +
                                std::to_string(size));
  cell_size_ = size;
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::setCropBox(const Eigen::Vector3f& min_pt,
                                                const Eigen::Vector3f& max_pt) {
  for (int a = 0; a < 3; ++a)
    if (!(min_pt[a] <= max_pt[a]))
      throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                  "::setCropBox] min must be <= max on every axis (axis " +
                                  std::to_string(a) + ": " + std::to_string(min_pt[a]) + " > " +
                                  std::to_string(max_pt[a]) + ")");
  crop_min_ = min_pt;
  crop_max_ = max_pt;
  crop_enabled_ = true;
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::setYaw(float yaw) {
  if (!std::isfinite(yaw))
    throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                "::setYaw] yaw must be finite");
  yaw_ = yaw;
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::groupPoints() {
  stats_ = VoxelFeatureStats();
  const PointCloud& cloud = *input_;
  const auto& indices = *indices_;
  const std::size_t n_in = indices.size();
  stats_.input_points = n_in;
  pts_.resize(n_in);
  cells_.resize(3 * n_in);
  src_index_.resize(n_in);

  const bool check_finite = !cloud.is_dense;
  const bool crop = crop_enabled_;
  const bool rotate = yaw_ != 0.0f;
  // Same float rotation as Eigen::AngleAxisf(yaw, UnitZ) applied by pcl::transformPointCloud.
  const float cy = std::cos(yaw_), sy = std::sin(yaw_);
  const double s = static_cast<double>(cell_size_);
  constexpr double kMax = static_cast<double>(kMaxCellCoord);
  std::int32_t mn[3] = {std::numeric_limits<std::int32_t>::max(),
                        std::numeric_limits<std::int32_t>::max(),
                        std::numeric_limits<std::int32_t>::max()};
  std::int32_t mx[3] = {std::numeric_limits<std::int32_t>::min(),
                        std::numeric_limits<std::int32_t>::min(),
                        std::numeric_limits<std::int32_t>::min()};

  std::size_t n = 0;
  for (std::size_t t = 0; t < n_in; ++t) {
    const auto index = indices[t];
    const PointT& p = cloud[index];
    if (check_finite && !pcl::isXYZFinite(p)) {
      ++stats_.nonfinite_points;
      continue;
    }
    if (crop && (p.x < crop_min_[0] || p.y < crop_min_[1] || p.z < crop_min_[2] ||
                 p.x > crop_max_[0] || p.y > crop_max_[1] || p.z > crop_max_[2])) {
      ++stats_.cropped_points;
      continue;
    }
    GridPoint q;
    if (rotate) {
      q.x = cy * p.x - sy * p.y;
      q.y = sy * p.x + cy * p.y;
    } else {
      q.x = p.x;
      q.y = p.y;
    }
    q.z = p.z;
    if constexpr (pcl::traits::has_intensity_v<PointT>)
      q.intensity = p.intensity;
    else
      q.intensity = 0.0f;
    const double fx = std::floor(static_cast<double>(q.x) / s);
    const double fy = std::floor(static_cast<double>(q.y) / s);
    const double fz = std::floor(static_cast<double>(q.z) / s);
    if (!(std::fabs(fx) <= kMax && std::fabs(fy) <= kMax && std::fabs(fz) <= kMax)) {
      ++stats_.out_of_range_points;
      continue;
    }
    const std::int32_t c[3] = {static_cast<std::int32_t>(fx), static_cast<std::int32_t>(fy),
                               static_cast<std::int32_t>(fz)};
    for (int a = 0; a < 3; ++a) {
      mn[a] = std::min(mn[a], c[a]);
      mx[a] = std::max(mx[a], c[a]);
      cells_[3 * n + a] = c[a];
    }
    pts_[n] = q;
    src_index_[n] = static_cast<std::uint32_t>(index);
    ++n;
  }
  stats_.used_points = n;
  pts_.resize(n);
  src_index_.resize(n);
  order_.resize(n);
  cell_begin_.clear();
  cell_coords_.clear();
  if (n == 0) {
    cell_begin_.push_back(0);
    return;
  }

  // Linear cell index in the occupied bounding box, x slowest: sorting by it orders the cells
  // lexicographically by (i, j, k).
  const std::uint64_t dy = static_cast<std::uint64_t>(static_cast<std::int64_t>(mx[1]) - mn[1] + 1);
  const std::uint64_t dz = static_cast<std::uint64_t>(static_cast<std::int64_t>(mx[2]) - mn[2] + 1);
  const std::uint64_t dx = static_cast<std::uint64_t>(static_cast<std::int64_t>(mx[0]) - mn[0] + 1);
  const int key_bits = detail::bitWidth(dx * dy * dz - 1);
  const int idx_bits = std::max(1, detail::bitWidth(n - 1));
  auto linearKey = [&](std::size_t i) {
    const std::int32_t* c = &cells_[3 * i];
    return (static_cast<std::uint64_t>(c[0] - mn[0]) * dy +
            static_cast<std::uint64_t>(c[1] - mn[1])) *
               dz +
           static_cast<std::uint64_t>(c[2] - mn[2]);
  };

  cell_begin_.reserve(n / 2 + 2);
  cell_coords_.reserve(n / 2 + 1);
  auto emitCell = [&](std::size_t begin, std::uint32_t first_point) {
    cell_begin_.push_back(static_cast<std::uint32_t>(begin));
    const std::int32_t* c = &cells_[3 * first_point];
    cell_coords_.push_back(CellCoord{c[0], c[1], c[2]});
  };

  if (key_bits + idx_bits <= 64) {
    // Pack (key, point) into one word and radix-sort on the key bits only (stable: points of a
    // cell stay in input order).
    keys_.resize(n);
    for (std::size_t i = 0; i < n; ++i) keys_[i] = (linearKey(i) << idx_bits) | i;
    detail::radixSortBits(keys_, tmp_, idx_bits, key_bits);
    const std::uint64_t idx_mask = (std::uint64_t(1) << idx_bits) - 1;
    std::uint64_t prev = ~std::uint64_t(0);
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint64_t k = keys_[t] >> idx_bits;
      const auto i = static_cast<std::uint32_t>(keys_[t] & idx_mask);
      order_[t] = i;
      if (k != prev) {
        emitCell(t, i);
        prev = k;
      }
    }
  } else {
    // Huge extent and many points: fall back to a comparison sort of (key, point) pairs.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kv(n);
    for (std::size_t i = 0; i < n; ++i) kv[i] = {linearKey(i), static_cast<std::uint32_t>(i)};
    std::sort(kv.begin(), kv.end());
    for (std::size_t t = 0; t < n; ++t) {
      order_[t] = kv[t].second;
      if (t == 0 || kv[t].first != kv[t - 1].first) emitCell(t, kv[t].second);
    }
  }
  cell_begin_.push_back(static_cast<std::uint32_t>(n));
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::cellFeatures(std::size_t c, float* f, double* cen) const {
  const std::uint32_t b = cell_begin_[c], e = cell_begin_[c + 1];
  const std::uint32_t n = e - b;
  const double inv_n = 1.0 / static_cast<double>(n);
  // Pass 1: centroid and mean reflectance.
  double sx = 0.0, sy = 0.0, sz = 0.0, si = 0.0;
  for (std::uint32_t t = b; t < e; ++t) {
    const GridPoint& p = pts_[order_[t]];
    sx += p.x;
    sy += p.y;
    sz += p.z;
    si += p.intensity;
  }
  const double mx = sx * inv_n, my = sy * inv_n, mz = sz * inv_n, mi = si * inv_n;
  cen[0] = mx;
  cen[1] = my;
  cen[2] = mz;
  f[kOccupancy] = 1.0f;
  f[kIntensityMean] = static_cast<float>(mi);
  f[kIntensityVariance] = 0.0f;
  f[kLinear] = f[kPlanar] = f[kScatter] = 0.0f;
  if (n == 1) return;
  // Pass 2: centred second moments.
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0, ii = 0.0;
  for (std::uint32_t t = b; t < e; ++t) {
    const GridPoint& p = pts_[order_[t]];
    const double dx = p.x - mx, dy = p.y - my, dz = p.z - mz, di = p.intensity - mi;
    xx += dx * dx;
    xy += dx * dy;
    xz += dx * dz;
    yy += dy * dy;
    yz += dy * dz;
    zz += dz * dz;
    ii += di * di;
  }
  f[kIntensityVariance] = static_cast<float>(ii * inv_n);
  if (n < 3) return;
  Eigen::Matrix3d cov;
  cov << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  cov *= inv_n;
  Eigen::Vector3d ev;  // ascending
  pcl::eigen33(cov, ev);
  const double l1 = std::max(ev[2], 0.0);
  const double l2 = std::min(std::max(ev[1], 0.0), l1);
  const double l3 = std::min(std::max(ev[0], 0.0), l2);
  if (!(l1 > 0.0)) return;
  const double inv_l1 = 1.0 / l1;
  f[kLinear] = static_cast<float>((l1 - l2) * inv_l1);
  f[kPlanar] = static_cast<float>((l2 - l3) * inv_l1);
  f[kScatter] = static_cast<float>(l3 * inv_l1);
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::computeFeatureGrid(SparseFeatureGrid& grid) {
  grid.reset(kNumVoxelFeatures);
  grid.setCellSize(cell_size_);
  grid.setYaw(yaw_);
  if (!initCompute()) {
    PCL_ERROR("[pcl_vote3deep::%s::computeFeatureGrid] No input dataset given!\n",
              getClassName().c_str());
    stats_ = VoxelFeatureStats();
    return;
  }
  groupPoints();
  const std::size_t cells = cell_coords_.size();
  SparseFeatureGrid::FeatureMatrix features(static_cast<Eigen::Index>(cells), kNumVoxelFeatures);
  double cen[3];
  for (std::size_t c = 0; c < cells; ++c)
    cellFeatures(c, features.data() + c * kNumVoxelFeatures, cen);
  stats_.occupied_cells = cells;
  grid.assign(std::move(cell_coords_), std::move(features));
  cell_coords_ = std::vector<CellCoord>();
  deinitCompute();
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::computeFeatureCloud(pcl::PointCloud<VoxelFeature>& cloud,
                                                         VoxelFeatureLocation location) {
  cloud.clear();
  if (!initCompute()) {
    PCL_ERROR("[pcl_vote3deep::%s::computeFeatureCloud] No input dataset given!\n",
              getClassName().c_str());
    stats_ = VoxelFeatureStats();
    return;
  }
  cloud.header = input_->header;
  groupPoints();
  const std::size_t cells = cell_coords_.size();
  cloud.resize(cells);
  const double s = static_cast<double>(cell_size_);
  float f[kNumVoxelFeatures];
  double cen[3];
  for (std::size_t c = 0; c < cells; ++c) {
    cellFeatures(c, f, cen);
    VoxelFeature& v = cloud[c];
    if (location == VoxelFeatureLocation::Centroid) {
      v.x = static_cast<float>(cen[0]);
      v.y = static_cast<float>(cen[1]);
      v.z = static_cast<float>(cen[2]);
    } else {
      const CellCoord& k = cell_coords_[c];
      v.x = static_cast<float>((k.x + 0.5) * s);
      v.y = static_cast<float>((k.y + 0.5) * s);
      v.z = static_cast<float>((k.z + 0.5) * s);
    }
    v.occupancy = f[kOccupancy];
    v.intensity_mean = f[kIntensityMean];
    v.intensity_variance = f[kIntensityVariance];
    v.c_linear = f[kLinear];
    v.c_planar = f[kPlanar];
    v.c_scatter = f[kScatter];
  }
  cloud.width = static_cast<std::uint32_t>(cells);
  cloud.height = 1;
  cloud.is_dense = true;
  stats_.occupied_cells = cells;
  deinitCompute();
}

template <typename PointT>
void VoxelFeatureEstimation<PointT>::applyFilter(PointCloud& output) {
  if (!input_) {
    PCL_WARN("[pcl_vote3deep::%s::applyFilter] No input dataset given!\n",
             getClassName().c_str());
    output.width = output.height = 0;
    output.clear();
    return;
  }
  groupPoints();
  const std::size_t cells = cell_coords_.size();
  output.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t b = cell_begin_[c], e = cell_begin_[c + 1];
    double sx = 0.0, sy = 0.0, sz = 0.0, si = 0.0;
    for (std::uint32_t t = b; t < e; ++t) {
      const GridPoint& p = pts_[order_[t]];
      sx += p.x;
      sy += p.y;
      sz += p.z;
      si += p.intensity;
    }
    const double inv_n = 1.0 / static_cast<double>(e - b);
    PointT& o = output[c];
    o = (*input_)[src_index_[order_[b]]];
    o.x = static_cast<float>(sx * inv_n);
    o.y = static_cast<float>(sy * inv_n);
    o.z = static_cast<float>(sz * inv_n);
    if constexpr (pcl::traits::has_intensity_v<PointT>) o.intensity = static_cast<float>(si * inv_n);
  }
  output.width = static_cast<std::uint32_t>(cells);
  output.height = 1;
  output.is_dense = true;
  stats_.occupied_cells = cells;
}

}  // namespace pcl_vote3deep

#define PCL_VOTE3DEEP_INSTANTIATE_VoxelFeatureEstimation(T) \
  template class pcl_vote3deep::VoxelFeatureEstimation<T>;
