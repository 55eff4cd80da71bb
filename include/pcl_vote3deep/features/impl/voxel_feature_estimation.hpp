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

#if defined(__SSE2__) && !defined(PCL_VOTE3DEEP_NO_SIMD)
#include <emmintrin.h>
#endif

#include "pcl_vote3deep/exports.h"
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

/// LSD radix sort of 64-bit values on bits [lo, lo + nbits), stable, with as few passes of at
/// most 13 bits as possible.  Sorts keys in place using tmp as the second buffer.
inline void radixSortBits(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp,
                          std::vector<std::uint32_t>& hist, int lo, int nbits) {
  constexpr int kMaxDigit = 13;
  const std::size_t n = keys.size();
  if (n < 2 || nbits <= 0) return;
  const int passes = (nbits + kMaxDigit - 1) / kMaxDigit;
  const int digit = (nbits + passes - 1) / passes;
  const std::size_t buckets = std::size_t(1) << digit;
  const std::uint64_t dmask = buckets - 1;
  hist.assign(buckets * static_cast<std::size_t>(passes), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t k = keys[i] >> lo;
    for (int p = 0; p < passes; ++p)
      ++hist[static_cast<std::size_t>(p) * buckets + ((k >> (p * digit)) & dmask)];
  }
  tmp.resize(n);
  std::uint64_t* src = keys.data();
  std::uint64_t* dst = tmp.data();
  for (int p = 0; p < passes; ++p) {
    std::uint32_t* h = hist.data() + static_cast<std::size_t>(p) * buckets;
    const int shift = lo + p * digit;
    // A pass where every key has the same digit changes nothing.
    if (h[(src[0] >> shift) & dmask] == n) continue;
    std::uint32_t sum = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::uint32_t c = h[b];
      h[b] = sum;
      sum += c;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t v = src[i];
      dst[h[(v >> shift) & dmask]++] = v;
    }
    std::swap(src, dst);
  }
  if (src != keys.data()) std::copy(src, src + n, keys.data());
}

/// Cell index floor(v / s) (v / s in double precision) into out; false if it is beyond
/// +-kMaxCellCoord or v is not finite.  The exact (slow) path of groupPoints.
inline bool cellIndex(float v, double s, std::int32_t& out) {
  constexpr double kLimit = static_cast<double>(kMaxCellCoord) + 2.0;
  const double f = std::floor(static_cast<double>(v) / s);
  if (!(f > -kLimit && f < kLimit)) return false;  // also rejects NaN
  const auto i = static_cast<std::int64_t>(f);
  if (i < -kMaxCellCoord || i > kMaxCellCoord) return false;
  out = static_cast<std::int32_t>(i);
  return true;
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
  const AxisAlignedBox box{min_pt, max_pt};
  if (const int a = box.invalidAxis(); a >= 0)
    throw std::invalid_argument("[pcl_vote3deep::" + getClassName() +
                                "::setCropBox] min must be <= max on every axis (axis " +
                                std::to_string(a) + ": " + std::to_string(min_pt[a]) + " > " +
                                std::to_string(max_pt[a]) + ")");
  crop_ = box;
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
  keys_.resize(n_in);
  src_index_.resize(n_in);
  slow_.resize(n_in);

  const bool check_finite = !cloud.is_dense;
  const bool crop = crop_enabled_;
  const bool rotate = yaw_ != 0.0f;
  // Same float rotation as Eigen::AngleAxisf(yaw, UnitZ) applied by pcl::transformPointCloud.
  const float cy = std::cos(yaw_), sy = std::sin(yaw_);
  auto toGrid = [&](const PointT& p) {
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
    return q;
  };
  const double s = static_cast<double>(cell_size_);
  const double inv_s = 1.0 / s;
  // Cell indices are floor(v * (1/s)) in double, computed branch-free (round to nearest by
  // adding 1.5 * 2^52, then step down if that is above v * (1/s)).  Points whose product lies
  // within 1e-9 of an integer (where it may differ from floor(v / s)) or beyond the coordinate
  // range are flagged and take the exact slow path below.  Each kept point is stored in pts_
  // (grid frame), its cell packed (as packCellCoord) in keys_, its input index in src_index_.
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52
  constexpr double kLim = static_cast<double>(kMaxCellCoord) + 1.0;
  constexpr std::int64_t kOff = std::int64_t(1) << 20;  // packCellCoord's offset
  constexpr std::uint64_t kMask21 = (std::uint64_t(1) << 21) - 1;
  constexpr std::uint64_t kDropped = ~std::uint64_t(0);
  auto pack = [&](std::int32_t cx, std::int32_t cy_, std::int32_t cz) {
    return ((static_cast<std::uint64_t>(cx + kOff) & kMask21) << 42) |
           ((static_cast<std::uint64_t>(cy_ + kOff) & kMask21) << 21) |
           (static_cast<std::uint64_t>(cz + kOff) & kMask21);
  };
  std::size_t n_slow = 0;
  double mnd[3], mxd[3];
#if defined(__SSE2__) && !defined(PCL_VOTE3DEEP_NO_SIMD)
  // SSE2 is part of the x86-64 baseline: no special flags, no ABI change.
  const __m128d v_inv = _mm_set1_pd(inv_s), v_round = _mm_set1_pd(kRound);
  const __m128d v_lim = _mm_set1_pd(kLim), v_eps = _mm_set1_pd(1e-9), v_one = _mm_set1_pd(1.0);
  const __m128d v_abs = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d v_true = _mm_castsi128_pd(_mm_set1_epi32(-1));
  __m128d mn_xy = _mm_set1_pd(kLim), mx_xy = _mm_set1_pd(-kLim);
  __m128d mn_z = mn_xy, mx_z = mx_xy;
  // floor(v * inv_s) per lane into f; returns the movemask of lanes needing the exact path.
  auto fastFloor = [&](__m128d v, __m128d& f) {
    __m128d t = _mm_mul_pd(v, v_inv);
    const __m128d in = _mm_cmplt_pd(_mm_and_pd(t, v_abs), v_lim);  // false for NaN
    t = _mm_and_pd(t, in);
    const __m128d r = _mm_sub_pd(_mm_add_pd(t, v_round), v_round);
    const __m128d near = _mm_cmplt_pd(_mm_and_pd(_mm_sub_pd(t, r), v_abs), v_eps);
    f = _mm_sub_pd(r, _mm_and_pd(_mm_cmpgt_pd(r, t), v_one));
    return _mm_movemask_pd(_mm_or_pd(near, _mm_andnot_pd(in, v_true)));
  };
#else
  for (int a = 0; a < 3; ++a) {
    mnd[a] = kLim;
    mxd[a] = -kLim;
  }
#endif

  // One pass: non-finite check, crop, rotation, cell index.
  std::size_t n = 0;
  for (std::size_t t = 0; t < n_in; ++t) {
    const auto index = indices[t];
    const PointT& p = cloud[index];
    if (check_finite && !pcl::isXYZFinite(p)) {
      ++stats_.nonfinite_points;
      continue;
    }
    if (crop && crop_.excludes(p.x, p.y, p.z)) {
      ++stats_.cropped_points;
      continue;
    }
    const GridPoint q = toGrid(p);
    pts_[n] = q;
    src_index_[n] = static_cast<std::uint32_t>(index);
#if defined(__SSE2__) && !defined(PCL_VOTE3DEEP_NO_SIMD)
    __m128d f_xy, f_z;
    const int slow_xy = fastFloor(_mm_set_pd(q.y, q.x), f_xy);
    const int slow_z = fastFloor(_mm_set_sd(q.z), f_z) & 1;
    mn_xy = _mm_min_pd(mn_xy, f_xy);
    mx_xy = _mm_max_pd(mx_xy, f_xy);
    mn_z = _mm_min_sd(mn_z, f_z);
    mx_z = _mm_max_sd(mx_z, f_z);
    const __m128i i_xy = _mm_cvttpd_epi32(f_xy);
    keys_[n] = pack(_mm_cvtsi128_si32(i_xy), _mm_cvtsi128_si32(_mm_shuffle_epi32(i_xy, 1)),
                    _mm_cvttsd_si32(f_z));
    const bool slow = (slow_xy | slow_z) != 0;
#else
    bool slow = false;
    const float v[3] = {q.x, q.y, q.z};
    std::int32_t c[3];
    for (int a = 0; a < 3; ++a) {
      double tv = static_cast<double>(v[a]) * inv_s;
      const bool in = (tv > -kLim) & (tv < kLim);
      tv = in ? tv : 0.0;
      const double r = (tv + kRound) - kRound;  // nearest integer
      slow |= !in | (std::fabs(tv - r) < 1e-9);
      const double f = r - ((r > tv) ? 1.0 : 0.0);
      mnd[a] = std::min(mnd[a], f);
      mxd[a] = std::max(mxd[a], f);
      c[a] = static_cast<std::int32_t>(f);
    }
    keys_[n] = pack(c[0], c[1], c[2]);
#endif
    slow_[n_slow] = static_cast<std::uint32_t>(n);
    n_slow += static_cast<std::size_t>(slow);
    ++n;
  }
#if defined(__SSE2__) && !defined(PCL_VOTE3DEEP_NO_SIMD)
  _mm_storeu_pd(mnd, mn_xy);
  _mm_storeu_pd(mxd, mx_xy);
  _mm_store_sd(mnd + 2, mn_z);
  _mm_store_sd(mxd + 2, mx_z);
#endif
  std::int32_t mn[3], mx[3];
  for (int a = 0; a < 3; ++a) {
    mn[a] = static_cast<std::int32_t>(mnd[a]);
    mx[a] = static_cast<std::int32_t>(mxd[a]);
  }

  // Exact path: floor(v / s) in double; drops points beyond the coordinate range.
  if (n_slow > 0) {
    bool any_out = false;
    for (std::size_t k = 0; k < n_slow; ++k) {
      const std::size_t i = slow_[k];
      const GridPoint& q = pts_[i];
      std::int32_t c[3];
      if (!detail::cellIndex(q.x, s, c[0]) || !detail::cellIndex(q.y, s, c[1]) ||
          !detail::cellIndex(q.z, s, c[2])) {
        keys_[i] = kDropped;
        any_out = true;
        continue;
      }
      keys_[i] = pack(c[0], c[1], c[2]);
      for (int a = 0; a < 3; ++a) {
        mn[a] = std::min(mn[a], c[a]);
        mx[a] = std::max(mx[a], c[a]);
      }
    }
    if (any_out) {
      std::size_t m = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (keys_[i] == kDropped) {
          ++stats_.out_of_range_points;
          continue;
        }
        keys_[m] = keys_[i];
        pts_[m] = pts_[i];
        src_index_[m] = src_index_[i];
        ++m;
      }
      n = m;
    }
  }
  stats_.used_points = n;
  keys_.resize(n);
  src_index_.resize(n);
  order_.resize(n);
  cell_begin_.clear();
  cell_coords_.clear();
  if (n == 0) {
    sorted_pts_.clear();
    cell_begin_.push_back(0);
    return;
  }

  // Sort key = cell coordinate relative to the occupied bounding box, one bit field per axis, x
  // most significant: sorting by it orders the cells lexicographically by (i, j, k), and the
  // cell coordinate decodes from the key without touching the points again.
  const int bx = detail::bitWidth(static_cast<std::uint64_t>(std::int64_t(mx[0]) - mn[0]));
  const int by = detail::bitWidth(static_cast<std::uint64_t>(std::int64_t(mx[1]) - mn[1]));
  const int bz = detail::bitWidth(static_cast<std::uint64_t>(std::int64_t(mx[2]) - mn[2]));
  const int key_bits = bx + by + bz;  // <= 63
  const int idx_bits = std::max(1, detail::bitWidth(n - 1));
  const std::uint64_t mask_y = (std::uint64_t(1) << by) - 1, mask_z = (std::uint64_t(1) << bz) - 1;
  // Packed cell (21 bits per axis, offset 2^20) -> compact key.
  const std::uint64_t base_x = static_cast<std::uint64_t>(mn[0] + kOff);
  const std::uint64_t base_y = static_cast<std::uint64_t>(mn[1] + kOff);
  const std::uint64_t base_z = static_cast<std::uint64_t>(mn[2] + kOff);
  auto compactKey = [&](std::uint64_t packed) {
    return ((((packed >> 42) & kMask21) - base_x) << (by + bz)) |
           ((((packed >> 21) & kMask21) - base_y) << bz) | ((packed & kMask21) - base_z);
  };
  auto decodeKey = [&](std::uint64_t k) {
    return CellCoord{
        static_cast<std::int32_t>(mn[0] + static_cast<std::int64_t>(k >> (by + bz))),
        static_cast<std::int32_t>(mn[1] + static_cast<std::int64_t>((k >> bz) & mask_y)),
        static_cast<std::int32_t>(mn[2] + static_cast<std::int64_t>(k & mask_z))};
  };

  if (key_bits + idx_bits <= 64) {
    // Pack (key, point) into one word and radix-sort on the key bits only (stable: points of a
    // cell stay in input order).
    for (std::size_t i = 0; i < n; ++i) keys_[i] = (compactKey(keys_[i]) << idx_bits) | i;
    detail::radixSortBits(keys_, tmp_, hist_, idx_bits, key_bits);
    const std::uint64_t idx_mask = (std::uint64_t(1) << idx_bits) - 1;
    // Branch-free run detection: a cell starts where the key changes.
    cell_begin_.resize(n + 1);
    tmp_.resize(n);  // cell keys
    std::size_t m = 0;
    std::uint64_t prev = ~std::uint64_t(0);
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint64_t k = keys_[t] >> idx_bits;
      order_[t] = static_cast<std::uint32_t>(keys_[t] & idx_mask);
      cell_begin_[m] = static_cast<std::uint32_t>(t);
      tmp_[m] = k;
      m += static_cast<std::size_t>(k != prev);
      prev = k;
    }
    cell_begin_.resize(m);
    cell_coords_.resize(m);
    for (std::size_t c = 0; c < m; ++c) cell_coords_[c] = decodeKey(tmp_[c]);
  } else {
    // More points than the key leaves bits for: comparison sort of (key, point) pairs.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kv(n);
    for (std::size_t i = 0; i < n; ++i)
      kv[i] = {compactKey(keys_[i]), static_cast<std::uint32_t>(i)};
    std::sort(kv.begin(), kv.end());
    for (std::size_t t = 0; t < n; ++t) {
      order_[t] = kv[t].second;
      if (t == 0 || kv[t].first != kv[t - 1].first) {
        cell_begin_.push_back(static_cast<std::uint32_t>(t));
        cell_coords_.push_back(decodeKey(kv[t].first));
      }
    }
  }
  cell_begin_.push_back(static_cast<std::uint32_t>(n));
  // The points in cell order, so the per-cell passes read memory sequentially (pts_ is half the
  // size of a PointXYZI cloud and mostly cache-resident, unlike the input).
  sorted_pts_.resize(n);
  for (std::size_t t = 0; t < n; ++t) sorted_pts_[t] = pts_[order_[t]];
}

template <typename PointT>
inline void VoxelFeatureEstimation<PointT>::cellMean(std::size_t c, double* mean) const {
  const std::uint32_t b = cell_begin_[c], e = cell_begin_[c + 1];
  double sx = 0.0, sy = 0.0, sz = 0.0, si = 0.0;
  for (std::uint32_t t = b; t < e; ++t) {
    const GridPoint& p = sorted_pts_[t];
    sx += p.x;
    sy += p.y;
    sz += p.z;
    si += p.intensity;
  }
  const double inv_n = 1.0 / static_cast<double>(e - b);
  mean[0] = sx * inv_n;
  mean[1] = sy * inv_n;
  mean[2] = sz * inv_n;
  mean[3] = si * inv_n;
}

template <typename PointT>
inline void VoxelFeatureEstimation<PointT>::cellFeatures(std::size_t c, float* f,
                                                         double* cen) const {
  const std::uint32_t b = cell_begin_[c], e = cell_begin_[c + 1];
  const std::uint32_t n = e - b;
  const double inv_n = 1.0 / static_cast<double>(n);
  // Pass 1: centroid and mean reflectance.
  double mean[4];
  cellMean(c, mean);
  const double mx = mean[0], my = mean[1], mz = mean[2], mi = mean[3];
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
    const GridPoint& p = sorted_pts_[t];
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
  // Coordinates are unique and in range by construction: the grid builds its hash index lazily,
  // on first lookup (the convolution engine may never need it).  Copy: keeps the scratch warm.
  grid.assignUnique(cell_coords_, std::move(features));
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
    PCL_WARN("[pcl_vote3deep::%s::applyFilter] No input dataset given!\n", getClassName().c_str());
    output.width = output.height = 0;
    output.clear();
    return;
  }
  groupPoints();
  const std::size_t cells = cell_coords_.size();
  output.resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    double mean[4];
    cellMean(c, mean);
    PointT& o = output[c];
    o = (*input_)[src_index_[order_[cell_begin_[c]]]];
    o.x = static_cast<float>(mean[0]);
    o.y = static_cast<float>(mean[1]);
    o.z = static_cast<float>(mean[2]);
    if constexpr (pcl::traits::has_intensity_v<PointT>) o.intensity = static_cast<float>(mean[3]);
  }
  output.width = static_cast<std::uint32_t>(cells);
  output.height = 1;
  output.is_dense = true;
  stats_.occupied_cells = cells;
}

}  // namespace pcl_vote3deep

#define PCL_INSTANTIATE_VoxelFeatureEstimation(T) \
  template class PCL_VOTE3DEEP_EXPORTS pcl_vote3deep::VoxelFeatureEstimation<T>;
