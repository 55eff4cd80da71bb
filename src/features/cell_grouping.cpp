// CellGrouping: points grouped by cell for VoxelFeatureEstimation (see the header).
#include "pcl_vote3deep/features/cell_grouping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#if defined(__SSE2__) && !defined(PCL_VOTE3DEEP_NO_SIMD)
#include <emmintrin.h>
#endif

namespace pcl_vote3deep {
namespace detail {

namespace {

/// Number of bits needed to represent v (0 for v = 0).
int bitWidth(std::uint64_t v) {
  int b = 0;
  while (v) {
    ++b;
    v >>= 1;
  }
  return b;
}

/// LSD radix sort of 64-bit values on bits [lo, lo + nbits), stable, with as few passes of at
/// most 13 bits as possible.  Sorts keys in place using tmp as the second buffer.
void radixSortBits(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& tmp,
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
/// +-kMaxCellCoord or v is not finite.  The exact (slow) path of group().
bool cellIndex(float v, double s, std::int32_t& out) {
  constexpr double kLimit = static_cast<double>(kMaxCellCoord) + 2.0;
  const double f = std::floor(static_cast<double>(v) / s);
  if (!(f > -kLimit && f < kLimit)) return false;  // also rejects NaN
  const auto i = static_cast<std::int64_t>(f);
  if (i < -kMaxCellCoord || i > kMaxCellCoord) return false;
  out = static_cast<std::int32_t>(i);
  return true;
}

}  // namespace

std::size_t CellGrouping::group(std::size_t n, double cell_size) {
  keys.resize(n);
  slow.resize(n);
  std::size_t dropped = 0;
  const double s = cell_size;
  const double inv_s = 1.0 / s;
  // Cell indices are floor(v * (1/s)) in double, computed branch-free (round to nearest by
  // adding 1.5 * 2^52, then step down if that is above v * (1/s)).  Points whose product lies
  // within 1e-9 of an integer (where it may differ from floor(v / s)) or beyond the coordinate
  // range are flagged and take the exact slow path below.  Each point's cell is packed (as
  // packCellCoord) in keys.
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52
  constexpr double kLim = static_cast<double>(kMaxCellCoord) + 1.0;
  constexpr std::int64_t kOff = std::int64_t(1) << 20;  // packCellCoord's offset
  constexpr std::uint64_t kMask21 = (std::uint64_t(1) << 21) - 1;
  constexpr std::uint64_t kDropped = ~std::uint64_t(0);
  auto pack = [&](std::int32_t cx, std::int32_t cy, std::int32_t cz) {
    return ((static_cast<std::uint64_t>(cx + kOff) & kMask21) << 42) |
           ((static_cast<std::uint64_t>(cy + kOff) & kMask21) << 21) |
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

  // One pass over the kept points: cell index, fast where exact.
  for (std::size_t i = 0; i < n; ++i) {
    const GridPoint& q = pts[i];
#if defined(__SSE2__) && !defined(PCL_VOTE3DEEP_NO_SIMD)
    __m128d f_xy, f_z;
    const int slow_xy = fastFloor(_mm_set_pd(q.y, q.x), f_xy);
    const int slow_z = fastFloor(_mm_set_sd(q.z), f_z) & 1;
    mn_xy = _mm_min_pd(mn_xy, f_xy);
    mx_xy = _mm_max_pd(mx_xy, f_xy);
    mn_z = _mm_min_sd(mn_z, f_z);
    mx_z = _mm_max_sd(mx_z, f_z);
    const __m128i i_xy = _mm_cvttpd_epi32(f_xy);
    keys[i] = pack(_mm_cvtsi128_si32(i_xy), _mm_cvtsi128_si32(_mm_shuffle_epi32(i_xy, 1)),
                   _mm_cvttsd_si32(f_z));
    const bool is_slow = (slow_xy | slow_z) != 0;
#else
    bool is_slow = false;
    const float v[3] = {q.x, q.y, q.z};
    std::int32_t c[3];
    for (int a = 0; a < 3; ++a) {
      double tv = static_cast<double>(v[a]) * inv_s;
      const bool in = (tv > -kLim) & (tv < kLim);
      tv = in ? tv : 0.0;
      const double r = (tv + kRound) - kRound;  // nearest integer
      is_slow |= !in | (std::fabs(tv - r) < 1e-9);
      const double f = r - ((r > tv) ? 1.0 : 0.0);
      mnd[a] = std::min(mnd[a], f);
      mxd[a] = std::max(mxd[a], f);
      c[a] = static_cast<std::int32_t>(f);
    }
    keys[i] = pack(c[0], c[1], c[2]);
#endif
    slow[n_slow] = static_cast<std::uint32_t>(i);
    n_slow += static_cast<std::size_t>(is_slow);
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
      const std::size_t i = slow[k];
      const GridPoint& q = pts[i];
      std::int32_t c[3];
      if (!cellIndex(q.x, s, c[0]) || !cellIndex(q.y, s, c[1]) || !cellIndex(q.z, s, c[2])) {
        keys[i] = kDropped;
        any_out = true;
        continue;
      }
      keys[i] = pack(c[0], c[1], c[2]);
      for (int a = 0; a < 3; ++a) {
        mn[a] = std::min(mn[a], c[a]);
        mx[a] = std::max(mx[a], c[a]);
      }
    }
    if (any_out) {
      std::size_t m = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (keys[i] == kDropped) {
          ++dropped;
          continue;
        }
        keys[m] = keys[i];
        pts[m] = pts[i];
        src_index[m] = src_index[i];
        ++m;
      }
      n = m;
    }
  }
  keys.resize(n);
  src_index.resize(n);
  order.resize(n);
  cell_begin.clear();
  cell_coords.clear();
  if (n == 0) {
    sorted_pts.clear();
    cell_begin.push_back(0);
    return dropped;
  }

  // Sort key = cell coordinate relative to the occupied bounding box, one bit field per axis, x
  // most significant: sorting by it orders the cells lexicographically by (i, j, k), and the
  // cell coordinate decodes from the key without touching the points again.
  const int bx = bitWidth(static_cast<std::uint64_t>(std::int64_t(mx[0]) - mn[0]));
  const int by = bitWidth(static_cast<std::uint64_t>(std::int64_t(mx[1]) - mn[1]));
  const int bz = bitWidth(static_cast<std::uint64_t>(std::int64_t(mx[2]) - mn[2]));
  const int key_bits = bx + by + bz;  // <= 63
  const int idx_bits = std::max(1, bitWidth(n - 1));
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
    for (std::size_t i = 0; i < n; ++i) keys[i] = (compactKey(keys[i]) << idx_bits) | i;
    radixSortBits(keys, tmp, hist, idx_bits, key_bits);
    const std::uint64_t idx_mask = (std::uint64_t(1) << idx_bits) - 1;
    // Branch-free run detection: a cell starts where the key changes.
    cell_begin.resize(n + 1);
    tmp.resize(n);  // cell keys
    std::size_t m = 0;
    std::uint64_t prev = ~std::uint64_t(0);
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint64_t k = keys[t] >> idx_bits;
      order[t] = static_cast<std::uint32_t>(keys[t] & idx_mask);
      cell_begin[m] = static_cast<std::uint32_t>(t);
      tmp[m] = k;
      m += static_cast<std::size_t>(k != prev);
      prev = k;
    }
    cell_begin.resize(m);
    cell_coords.resize(m);
    for (std::size_t c = 0; c < m; ++c) cell_coords[c] = decodeKey(tmp[c]);
  } else {
    // More points than the key leaves bits for: comparison sort of (key, point) pairs.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kv(n);
    for (std::size_t i = 0; i < n; ++i)
      kv[i] = {compactKey(keys[i]), static_cast<std::uint32_t>(i)};
    std::sort(kv.begin(), kv.end());
    for (std::size_t t = 0; t < n; ++t) {
      order[t] = kv[t].second;
      if (t == 0 || kv[t].first != kv[t - 1].first) {
        cell_begin.push_back(static_cast<std::uint32_t>(t));
        cell_coords.push_back(decodeKey(kv[t].first));
      }
    }
  }
  cell_begin.push_back(static_cast<std::uint32_t>(n));
  // The points in cell order, so the per-cell passes read memory sequentially (pts is half the
  // size of a PointXYZI cloud and mostly cache-resident, unlike the input).
  sorted_pts.resize(n);
  for (std::size_t t = 0; t < n; ++t) sorted_pts[t] = pts[order[t]];
  return dropped;
}

}  // namespace detail
}  // namespace pcl_vote3deep
