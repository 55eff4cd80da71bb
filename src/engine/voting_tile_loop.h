// Internal: the tile traversal shared by the generic and the AVX-512 voting kernels.
#pragma once

#include <algorithm>

#include "voting_kernels.h"

namespace pcl_vote3deep {
namespace detail {

/// Calls fn(a, b) for every maximal run [a, b] of taps in [lo, hi] whose output column
/// cols[-tap] is live (not null): pruned columns take no votes, and every live column's
/// arithmetic stays as without them.
template <class Fn>
inline void forEachLiveRun(int lo, int hi, float* const* cols, Fn&& fn) {
  for (int a = lo; a <= hi;) {
    if (!cols[-a]) {
      ++a;
      continue;
    }
    int b = a;
    while (b + 1 <= hi && cols[-(b + 1)]) ++b;
    fn(a, b);
    a = b + 1;
  }
}

/// Calls inner(r0, r1, wp_dx, dy0, dy1, col_row) once per non-empty input column of the window
/// and kernel tap row dx, with the column's sorted cells [r0, r1): col_row[-dy] is the output
/// column of tap (dx, dy) for dy in [dy0, dy1], wp_dx the packed weights of tap (dx, 0).  The
/// order is fixed (dx, tx, wy, cell), so results are bitwise reproducible.
template <class Inner>
inline void traverseTileColumns(const TileJob& j, Inner&& inner) {
  const int tap_stride = j.cin * j.lanes;
  for (int dx = 0; dx < j.kx; ++dx) {
    const float* wp_dx = j.wp + static_cast<std::size_t>(dx) * j.ky * tap_stride;
    for (int tx = 0; tx < j.tile_x; ++tx) {
      float* const* out_row = j.columns + static_cast<std::size_t>(tx) * j.tile_y;
      if (j.pruned &&
          std::none_of(out_row, out_row + j.tile_y, [](float* c) { return c != nullptr; }))
        continue;  // a row of pruned columns: nothing to vote into
      for (std::int32_t k = j.row_start[tx + dx], k1 = j.row_start[tx + dx + 1]; k < k1; ++k) {
        const int wy = j.row_wy[k];
        const std::int32_t col = j.row_col[k];
        const int dy0 = std::max(0, wy - j.tile_y + 1);
        const int dy1 = std::min(j.ky - 1, wy);
        const std::int32_t r0 = j.col_start[col], r1 = r0 + j.col_count[col];
        float* const* col_row = out_row + wy;
        if (j.y_stride > 1) {
          // The live taps r, r + t, ... as one run q0..q1 over the packed weights, their
          // columns through a compacted pointer array (cr[-q] = column of tap r + q t).
          const int t = j.y_stride;
          const int r = ((j.y_origin + wy) % t + t) % t;
          const int q0 = dy0 <= r ? 0 : (dy0 - r + t - 1) / t;
          if (dy1 < r) continue;
          const int q1 = (dy1 - r) / t;
          float* packed[256];
          float* const* cr = packed + 255;
          const float* wp_r =
              j.wp_ys + (static_cast<std::size_t>(dx) * t + r) * j.ys_taps * tap_stride;
          for (int q = q0; q <= q1; ++q) packed[255 - q] = col_row[-(r + q * t)];
          forEachLiveRun(q0, q1, cr, [&](int a, int b) { inner(r0, r1, wp_r, a, b, cr); });
          continue;
        }
        if (!j.pruned) {
          inner(r0, r1, wp_dx, dy0, dy1, col_row);
          continue;
        }
        forEachLiveRun(dy0, dy1, col_row,
                       [&](int a, int b) { inner(r0, r1, wp_dx, a, b, col_row); });
      }
    }
  }
}

/// Like traverseTileColumns(), but calls inner(r, wp_dx, dy0, dy1, col_row, offset) for every
/// input cell r of each column, offset = the cell's position in the output z arrays.
template <class Inner>
inline void traverseTile(const TileJob& j, Inner&& inner) {
  traverseTileColumns(j, [&](std::int32_t r0, std::int32_t r1, const float* wp_dx, int dy0, int dy1,
                             float* const* col_row) {
    for (std::int32_t r = r0; r < r1; ++r)
      inner(r, wp_dx, dy0, dy1, col_row, (j.in_z[r] - j.zlo) * j.cout);
  });
}

}  // namespace detail
}  // namespace pcl_vote3deep
