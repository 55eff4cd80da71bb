// SparseVotingConvolution: forward by voting over output tiles, backward, L1 penalty.
//
// Algorithm (exact eq. 1 on the footprint union, see the header):
//  1. The active input cells (non-zero feature vectors) are sorted by column (x, y), then z, and
//     indexed by column (a dense 2D table over the bounding box, or a hash map when the cells
//     are spread too far for one).
//  2. The output plane is cut into square tiles of T x T columns; a tile exists if some input
//     column's footprint reaches it.  Tiles are independent, so threads take whole tiles and
//     every output value is accumulated in one fixed order: results do not depend on the
//     thread count (bitwise).
//  3. Per tile: the voted cells are the z-bitmasks of the window's input columns dilated by the
//     kernel (separably: z, then y, then x).  Every voted column gets a dense z array of Cout
//     floats per z; every input cell then casts, for each tap column (dx, dy), ONE contiguous
//     vote vector of kz * Cout lanes, v = sum_c h[c] * wp[dx][dy][c][:], added into the output
//     column at its z.  That is the whole flipped kernel applied as small dense AXPYs -- no hash
//     look-ups in the inner loop, wide SIMD (AVX-512 kernel chosen at run time), and exactly
//     cells_in * volume * Cin * Cout useful multiply-adds.  For short vote vectors (kz * Cout
//     <= 13, e.g. the final 1-map layer) the AVX-512 kernel instead walks a flat list of the
//     non-zero input features and skips the zero channels (see voting_kernels_avx512.cpp).
//  4. Bias, ReLU and pruning are applied while the tile's voted cells are emitted.
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "score_bound.h"
#include "voting_kernels.h"

namespace pcl_vote3deep {

namespace {

std::atomic<int> g_score_bound{-1};  // -1: not yet read from the environment

bool scoreBoundEnabled() {
  int v = g_score_bound.load(std::memory_order_relaxed);
  if (v < 0) {
    const char* e = std::getenv("VOTE3DEEP_SCORE_BOUND");
    v = (e && *e && std::string(e) != "0") ? 1 : 0;
    g_score_bound.store(v, std::memory_order_relaxed);
  }
  return v == 1;
}

/// dx blocks of ScoreBound: more blocks bound tighter and cost more per tile.
int scoreBoundBlocks(int kx) {
  static const int blocks = [] {
    const char* e = std::getenv("VOTE3DEEP_SCORE_BOUND_BLOCKS");
    return e && *e ? std::max(1, std::atoi(e)) : 2;
  }();
  return std::min(kx, blocks);
}

/// Bits set in v (no popcnt instruction in the baseline x86-64 build: the builtin is a call).
inline int popcount64(std::uint64_t v) {
  v = v - ((v >> 1) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<int>((v * 0x0101010101010101ULL) >> 56);
}

inline int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
inline int floorMod(int a, int b) { return a - floorDiv(a, b) * b; }
inline std::uint64_t packColumn(int x, int y) { return packCellCoord(CellCoord{x, y, 0}); }

/// Active input cells sorted by column then z, with a column index.
struct SortedInput {
  int cin = 0;
  std::vector<CellCoord> coords;
  std::vector<std::int32_t> z, rows;
  std::vector<float> f;
  // Non-zero features as a flat list (see detail::TileJob::nz_start): the AVX-512 kernel for
  // short vote vectors skips zero channels (hidden maps are sparse after ReLU).
  std::vector<std::int32_t> nz_start, nz_z, nz_c;
  std::vector<float> nz_v;
  std::size_t nonzero = 0;  // non-zero features in total
  std::vector<std::int32_t> col_x, col_y, col_start, col_count;
  int zmin = 0, zmax = 0, xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  bool dense = false;
  int gx0 = 0, gy0 = 0, gnx = 0, gny = 0;
  std::vector<std::int32_t> grid;  // dense: column of (x, y), -1 elsewhere
  bool grid_clean = true;          // grid holds -1 but at the columns col_x / col_y
  CellHashMap hash;
  std::vector<std::int32_t> active, col_of, fill, order;  // build() scratch (kept for reuse)

  std::int32_t findColumn(int x, int y) const {
    if (dense) {
      const int gx = x - gx0, gy = y - gy0;
      if (gx < 0 || gy < 0 || gx >= gnx || gy >= gny) return -1;
      return grid[static_cast<std::size_t>(gx) * gny + gy];
    }
    return static_cast<std::int32_t>(hash.find(packColumn(x, y)));
  }

  /// Builds from n cells (coords[i], features feat + i * row_stride, cin of them: a slice of
  /// wider rows where row_stride > cin); cells with all-zero features
  /// are skipped.  rows[k] is the input row of sorted cell k.  The dense features f are built
  /// when `dense_features`, the flat non-zero lists when `nonzero_lists` (each kernel reads one
  /// of them; the other would be written for nothing).  `nonzero` is counted either way.
  void build(const CellCoord* cc, const float* feat, std::size_t n, int channels,
             std::size_t row_stride, bool dense_features = true, bool nonzero_lists = true) {
    // The dense column table stays allocated and all -1 between builds: only the entries the
    // last build set are reset (a 360-degree frame's table is ~2 MB; the cells touch a few %).
    if (!grid_clean) {
      std::fill(grid.begin(), grid.end(), -1);
    } else if (dense) {
      for (std::size_t c = 0; c < col_x.size(); ++c)
        grid[static_cast<std::size_t>(col_x[c] - gx0) * gny + (col_y[c] - gy0)] = -1;
    }
    grid_clean = true;
    dense = false;
    cin = channels;
    // Branch-free (a cell's zero pattern is unpredictable): every cell is written, the count
    // advances for active ones.
    active.resize(n);
    std::size_t na = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float* h = feat + i * row_stride;
      bool nz = false;
      for (int c = 0; c < cin; ++c) nz |= h[c] != 0.0f;
      active[na] = static_cast<std::int32_t>(i);
      na += nz;
    }
    active.resize(na);
    coords.resize(na);
    z.resize(na);
    rows.resize(na);
    f.resize(dense_features ? na * static_cast<std::size_t>(cin) : 0);
    // Sized for all features (the lists are written branch-free, see below); only the first
    // nonzero entries are meaningful.
    const std::size_t nz_size = nonzero_lists ? na * static_cast<std::size_t>(cin) : 0;
    nz_start.resize(nonzero_lists ? na + 1 : 0);
    nz_z.resize(nz_size);
    nz_c.resize(nz_size);
    nz_v.resize(nz_size);
    nonzero = 0;
    col_x.clear();
    col_y.clear();
    col_start.clear();
    col_count.clear();
    if (na == 0) return;
    xmin = xmax = cc[active[0]].x;
    ymin = ymax = cc[active[0]].y;
    zmin = zmax = cc[active[0]].z;
    for (std::int32_t i : active) {
      const CellCoord& c = cc[i];
      xmin = std::min(xmin, c.x), xmax = std::max(xmax, c.x);
      ymin = std::min(ymin, c.y), ymax = std::max(ymax, c.y);
      zmin = std::min(zmin, c.z), zmax = std::max(zmax, c.z);
    }
    const std::uint64_t area = static_cast<std::uint64_t>(xmax - xmin + 1) * (ymax - ymin + 1);
    dense = area <= std::max<std::uint64_t>(std::uint64_t(1) << 22, 16 * na);
    col_of.resize(na);
    if (dense) {
      gx0 = xmin, gy0 = ymin, gnx = xmax - xmin + 1, gny = ymax - ymin + 1;
      if (grid.size() < area) grid.resize(area, -1);  // the rest is -1 already
      grid_clean = false;  // until every entry set below is one of col_x / col_y
    } else {
      hash.clear();
      hash.reserve(na);
    }
    for (std::size_t k = 0; k < na; ++k) {
      const CellCoord& c = cc[active[k]];
      std::int32_t id;
      if (dense) {
        std::int32_t& g = grid[static_cast<std::size_t>(c.x - gx0) * gny + (c.y - gy0)];
        if (g < 0) {
          g = static_cast<std::int32_t>(col_x.size());
          col_x.push_back(c.x), col_y.push_back(c.y), col_count.push_back(0);
        }
        id = g;
      } else {
        id = static_cast<std::int32_t>(
            hash.insert(packColumn(c.x, c.y), static_cast<std::int64_t>(col_x.size())));
        if (id == static_cast<std::int32_t>(col_x.size()))
          col_x.push_back(c.x), col_y.push_back(c.y), col_count.push_back(0);
      }
      col_of[k] = id;
      ++col_count[id];
    }
    grid_clean = true;
    col_start.resize(col_count.size());
    std::int32_t s = 0;
    for (std::size_t i = 0; i < col_count.size(); ++i) col_start[i] = s, s += col_count[i];
    fill = col_start;
    order.resize(na);
    for (std::size_t k = 0; k < na; ++k) order[fill[col_of[k]]++] = active[k];
    for (std::size_t i = 0; i < col_count.size(); ++i) {
      auto b = order.begin() + col_start[i], e = b + col_count[i];
      const auto by_z = [&](std::int32_t a, std::int32_t q) { return cc[a].z < cc[q].z; };
      // A layer's output is already z-sorted per column: checking is cheaper than sorting.
      if (!std::is_sorted(b, e, by_z)) std::sort(b, e, by_z);
    }
    std::int32_t e = 0;  // non-zero entries so far
    if (nonzero_lists) nz_start[0] = 0;
    for (std::size_t k = 0; k < na; ++k) {
      const std::int32_t i = order[k];
      coords[k] = cc[i];
      z[k] = cc[i].z;
      rows[k] = i;
      const float* src = feat + static_cast<std::size_t>(i) * row_stride;
      if (dense_features) std::copy(src, src + cin, &f[k * cin]);
      if (nonzero_lists) {
        for (int c = 0; c < cin; ++c) {
          const float v = src[c];
          nz_z[e] = z[k], nz_c[e] = c, nz_v[e] = v;
          e += v != 0.0f;
        }
        nz_start[k + 1] = e;
      } else {
        for (int c = 0; c < cin; ++c) e += src[c] != 0.0f;
      }
    }
    nonzero = static_cast<std::size_t>(e);
  }
};

/// Per-thread buffers of one tile.
struct TileScratch {
  std::vector<std::int32_t> window;
  std::vector<std::int32_t> row_start, row_wy, row_col;  // non-empty window cells per row
  std::vector<std::uint64_t> colmask, ymask, omask;
  std::vector<std::int32_t> slot;
  std::vector<std::size_t> offset;  // of each voted column's pointer in acc
  std::vector<float*> columns;
  std::vector<float> acc;
  int zlo_in = 0, zt = 0, words = 0, nslots = 0;
  std::size_t nvoted = 0;    // voted cells of the live columns
  std::size_t ndropped = 0;  // voted cells of the columns buildTile's `live` left out
};

/// The calling thread's tile buffers: they live across calls (OpenMP keeps its threads), so no
/// page faults per call.  (Every use of a thread_local in a shared library is a call: look it
/// up once per region or task.)
TileScratch& tileScratch() {
  static thread_local TileScratch s;
  return s;
}

struct TileResult {
  std::vector<CellCoord> coords;
  std::vector<float> features;
  std::vector<float> pre;          // cache: z of voted cells
  std::vector<std::int32_t> kept;  // cache: local output index of each voted cell, or -1
  std::vector<ScoredCell> scores;
  std::size_t voted = 0;
  std::size_t scored = 0;  // voted cells of the columns voted into (ScoreBound)
  std::uint64_t nnz = 0;
  void clear() {  // features keep their size (TileResult is reused; see run())
    coords.clear(), pre.clear(), kept.clear(), scores.clear();
    voted = 0, scored = 0, nnz = 0;
  }
};

inline void setBits(std::uint64_t* w, int lo, int n) {
  for (int b = lo; b < lo + n;) {
    const int word = b >> 6, bit = b & 63;
    const int take = std::min(64 - bit, lo + n - b);
    const std::uint64_t m =
        take == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << take) - 1) << bit;
    w[word] |= m;
    b += take;
  }
}

struct Geometry {
  int kx, ky, kz, I, J, K, cin, cout, lanes, T, WX, WY;
};

/// Builds window, voted masks and zeroed output columns of tile (tx, ty); `live`, if set, names
/// the only output columns that get one (the others stay null, their voted cells counted in
/// s.ndropped).  Returns false if the tile has no voted cell.
bool buildTile(const SortedInput& in, const Geometry& g, int tile_x, int tile_y, TileScratch& s,
               const std::function<bool(int, int)>& live = {}) {
  const int x0 = tile_x * g.T, y0 = tile_y * g.T;
  const std::size_t nwin = static_cast<std::size_t>(g.WX) * g.WY;
  s.window.resize(nwin);
  s.row_start.resize(g.WX + 1);
  s.row_wy.clear();
  s.row_col.clear();
  int zlo = 0, zhi = 0;
  bool any = false;
  for (int wx = 0; wx < g.WX; ++wx)
    for (int wy = 0; wy < g.WY; ++wy) {
      if (wy == 0) s.row_start[wx] = static_cast<std::int32_t>(s.row_wy.size());
      const std::int32_t col = in.findColumn(x0 - g.I + wx, y0 - g.J + wy);
      s.window[static_cast<std::size_t>(wx) * g.WY + wy] = col;
      if (col < 0) continue;
      s.row_wy.push_back(wy);
      s.row_col.push_back(col);
      const int a = in.z[in.col_start[col]], b = in.z[in.col_start[col] + in.col_count[col] - 1];
      if (!any) zlo = a, zhi = b, any = true;
      zlo = std::min(zlo, a), zhi = std::max(zhi, b);
    }
  s.row_start[g.WX] = static_cast<std::int32_t>(s.row_wy.size());
  if (!any) return false;
  s.zlo_in = zlo;
  s.zt = zhi - zlo + g.kz;
  s.words = (s.zt + 63) / 64;
  const int W = s.words;
  s.colmask.assign(nwin * W, 0);
  s.ymask.assign(static_cast<std::size_t>(g.WX) * g.T * W, 0);
  s.omask.assign(static_cast<std::size_t>(g.T) * g.T * W, 0);
  for (int wx = 0; wx < g.WX; ++wx)
    for (int wy = 0; wy < g.WY; ++wy) {
      const std::int32_t col = s.window[static_cast<std::size_t>(wx) * g.WY + wy];
      if (col < 0) continue;
      std::uint64_t* m = &s.colmask[(static_cast<std::size_t>(wx) * g.WY + wy) * W];
      for (std::int32_t r = in.col_start[col], e = r + in.col_count[col]; r < e; ++r)
        setBits(m, in.z[r] - zlo, g.kz);
      const int ty0 = std::max(0, wy - g.ky + 1), ty1 = std::min(g.T - 1, wy);
      for (int ty = ty0; ty <= ty1; ++ty) {
        std::uint64_t* d = &s.ymask[(static_cast<std::size_t>(wx) * g.T + ty) * W];
        for (int k = 0; k < W; ++k) d[k] |= m[k];
      }
    }
  for (int wx = 0; wx < g.WX; ++wx)
    for (int ty = 0; ty < g.T; ++ty) {
      const std::uint64_t* m = &s.ymask[(static_cast<std::size_t>(wx) * g.T + ty) * W];
      bool nz = false;
      for (int k = 0; k < W; ++k) nz |= m[k] != 0;
      if (!nz) continue;
      const int tx0 = std::max(0, wx - g.kx + 1), tx1 = std::min(g.T - 1, wx);
      for (int tx = tx0; tx <= tx1; ++tx) {
        std::uint64_t* d = &s.omask[(static_cast<std::size_t>(tx) * g.T + ty) * W];
        for (int k = 0; k < W; ++k) d[k] |= m[k];
      }
    }
  const std::size_t ncols = static_cast<std::size_t>(g.T) * g.T;
  s.slot.assign(ncols, -1);
  s.offset.resize(ncols);
  s.nslots = 0;
  s.nvoted = 0;
  s.ndropped = 0;
  // Each voted column gets a dense z array over the span of its own voted cells [lo, hi] (a
  // column near the ground holds a few of the tile's z levels): its pointer is biased so that
  // the kernels index it by (z - zlo_in) * cout as if it spanned the tile's whole z range.  A
  // column's first write is its lowest voted cell (the lowest vote of the lowest input cell
  // that reaches it); past its highest one the kernels touch at most lanes + 16 more floats
  // (the AVX-512 register windows add zeros there), hence the padding.
  const std::size_t pad = static_cast<std::size_t>(g.lanes) + 32;
  std::size_t end = 0;
  for (std::size_t c = 0; c < ncols; ++c) {
    const std::uint64_t* m = &s.omask[c * W];
    int bits = 0, lo = -1, hi = -1;
    for (int k = 0; k < W; ++k) {
      if (!m[k]) continue;
      bits += popcount64(m[k]);
      if (lo < 0) lo = k * 64 + __builtin_ctzll(m[k]);
      hi = k * 64 + 63 - __builtin_clzll(m[k]);
    }
    if (!bits) continue;
    if (live && !live(x0 + static_cast<int>(c) / g.T, y0 + static_cast<int>(c) % g.T)) {
      s.ndropped += static_cast<std::size_t>(bits);  // no z array, no votes, not emitted
      continue;
    }
    s.slot[c] = s.nslots++;
    s.nvoted += static_cast<std::size_t>(bits);
    const std::size_t first = static_cast<std::size_t>(lo) * g.cout;
    const std::size_t region = std::max(end, first);
    s.offset[c] = region - first;
    end = region + static_cast<std::size_t>(hi - lo + 1) * g.cout + pad;
  }
  if (s.nslots == 0 && s.ndropped == 0) return false;
  s.acc.assign(end, 0.0f);
  s.columns.assign(ncols + g.ky + 1, nullptr);
  for (std::size_t c = 0; c < ncols; ++c)
    if (s.slot[c] >= 0) s.columns[c] = s.acc.data() + s.offset[c];
  return true;
}

detail::TileJob makeJob(const SortedInput& in, const Geometry& g, const TileScratch& s,
                        const float* wp, const float* wz) {
  detail::TileJob j;
  j.kx = g.kx, j.ky = g.ky, j.kz = g.kz;
  j.tile_x = g.T, j.tile_y = g.T, j.window_y = g.WY;
  j.cin = g.cin, j.cout = g.cout, j.lanes = g.lanes;
  j.window = s.window.data();
  j.row_start = s.row_start.data();
  j.row_wy = s.row_wy.data();
  j.row_col = s.row_col.data();
  j.col_start = in.col_start.data();
  j.col_count = in.col_count.data();
  j.in_z = in.z.data();
  j.in_f = in.f.data();
  j.nz_start = in.nz_start.data();
  j.nz_z = in.nz_z.data();
  j.nz_c = in.nz_c.data();
  j.nz_v = in.nz_v.data();
  j.zlo = s.zlo_in;
  j.wp = wp;
  j.wz = wz;
  j.columns = s.columns.data();
  return j;
}

/// Calls fn(tx, ty, zi, column_values) for every voted cell of the tile in emission order
/// (column_values: the cell's cout accumulated values, writable).
template <class Fn>
void forEachVoted(const Geometry& g, const TileScratch& s, Fn&& fn) {
  const int W = s.words;
  for (int tx = 0; tx < g.T; ++tx)
    for (int ty = 0; ty < g.T; ++ty) {
      const std::size_t c = static_cast<std::size_t>(tx) * g.T + ty;
      float* col = s.columns[c];
      if (s.slot[c] < 0 || !col) continue;  // unvoted, or pruned by ScoreBound
      const std::uint64_t* m = &s.omask[c * W];
      for (int k = 0; k < W; ++k) {
        std::uint64_t bits = m[k];
        while (bits) {
          const int zi = k * 64 + __builtin_ctzll(bits);
          bits &= bits - 1;
          fn(tx, ty, zi, col + static_cast<std::size_t>(zi) * g.cout);
        }
      }
    }
}

struct TileList {
  int T = 1;
  std::vector<std::pair<int, int>> tiles;
};

TileList makeTiles(const SortedInput& in, const Geometry& g0) {
  TileList tl;
  tl.T = g0.T;
  const int T = g0.T;
  if (in.col_x.empty()) return tl;
  const int tx0 = floorDiv(in.xmin - g0.I, T), tx1 = floorDiv(in.xmax + g0.I, T);
  const int ty0 = floorDiv(in.ymin - g0.J, T), ty1 = floorDiv(in.ymax + g0.J, T);
  const std::uint64_t area = static_cast<std::uint64_t>(tx1 - tx0 + 1) * (ty1 - ty0 + 1);
  if (area <= std::max<std::uint64_t>(1u << 22, 8 * in.col_x.size())) {
    const int ny = ty1 - ty0 + 1;
    std::vector<std::uint8_t> mark(area, 0);
    for (std::size_t c = 0; c < in.col_x.size(); ++c) {
      const int a0 = floorDiv(in.col_x[c] - g0.I, T) - tx0,
                a1 = floorDiv(in.col_x[c] + g0.I, T) - tx0;
      const int b0 = floorDiv(in.col_y[c] - g0.J, T) - ty0,
                b1 = floorDiv(in.col_y[c] + g0.J, T) - ty0;
      for (int a = a0; a <= a1; ++a)
        for (int b = b0; b <= b1; ++b) mark[static_cast<std::size_t>(a) * ny + b] = 1;
    }
    for (std::size_t i = 0; i < area; ++i)
      if (mark[i])
        tl.tiles.emplace_back(tx0 + static_cast<int>(i / ny), ty0 + static_cast<int>(i % ny));
  } else {
    for (std::size_t c = 0; c < in.col_x.size(); ++c) {
      const int a0 = floorDiv(in.col_x[c] - g0.I, T), a1 = floorDiv(in.col_x[c] + g0.I, T);
      const int b0 = floorDiv(in.col_y[c] - g0.J, T), b1 = floorDiv(in.col_y[c] + g0.J, T);
      for (int a = a0; a <= a1; ++a)
        for (int b = b0; b <= b1; ++b) tl.tiles.emplace_back(a, b);
    }
    std::sort(tl.tiles.begin(), tl.tiles.end());
    tl.tiles.erase(std::unique(tl.tiles.begin(), tl.tiles.end()), tl.tiles.end());
  }
  return tl;
}

}  // namespace

struct SparseVotingConvolution::Impl {
  static Geometry geometry(const SparseVotingConvolution& L, const SortedInput& in) {
    Geometry g;
    g.kx = L.kernel_.x, g.ky = L.kernel_.y, g.kz = L.kernel_.z;
    g.I = g.kx / 2, g.J = g.ky / 2, g.K = g.kz / 2;
    g.cin = L.in_channels_, g.cout = L.out_channels_;
    g.lanes = detail::paddedLanes(g.kz * g.cout);
    const int zspan = in.col_x.empty() ? 1 : in.zmax - in.zmin + g.kz;
    const long stride = static_cast<long>(zspan) * g.cout + g.lanes;
    const long budget = 48 * 1024;  // floats of output columns per tile (L2 resident)
    const long cols = std::max(16L, std::min(4096L, budget / stride));
    g.T = std::max(4, std::min(64, static_cast<int>(std::sqrt(static_cast<double>(cols)))));
    g.WX = g.T + g.kx - 1, g.WY = g.T + g.ky - 1;
    return g;
  }

  /// wp[((dx * ky + dy) * cin + c) * lanes + m * cout + o] = w(dx, dy, kz - 1 - m, c, o).
  static detail::AlignedFloats pack(const SparseVotingConvolution& L, const Geometry& g) {
    detail::AlignedFloats wp(static_cast<std::size_t>(g.kx) * g.ky * g.cin * g.lanes, 0.0f);
    for (int dx = 0; dx < g.kx; ++dx)
      for (int dy = 0; dy < g.ky; ++dy)
        for (int dz = 0; dz < g.kz; ++dz)
          for (int c = 0; c < g.cin; ++c)
            for (int o = 0; o < g.cout; ++o) {
              const int m = g.kz - 1 - dz;
              wp[((static_cast<std::size_t>(dx) * g.ky + dy) * g.cin + c) * g.lanes + m * g.cout +
                 o] = L.weights_[((static_cast<std::size_t>(dx) * g.ky + dy) * g.kz + dz) * g.cin *
                                     g.cout +
                                 c * g.cout + o];
            }
    return wp;
  }

  /// detail::TileJob::wz from wp (empty where the short-vote kernel is not used).
  static detail::AlignedFloats padFront(const detail::AlignedFloats& wp, const Geometry& g) {
    const int regs = detail::narrowRegisters(g.lanes, g.kz * g.cout);
    if (regs == 0) return {};
    const std::size_t blocks = wp.size() / g.lanes, block = 32 * static_cast<std::size_t>(regs);
    detail::AlignedFloats wz(blocks * block, 0.0f);
    for (std::size_t b = 0; b < blocks; ++b)
      std::copy(wp.begin() + b * g.lanes, wp.begin() + (b + 1) * g.lanes,
                wz.begin() + b * block + 16 * regs);
    return wz;
  }
};

SparseVotingConvolution::SparseVotingConvolution(int in_channels, int out_channels,
                                                 KernelSize kernel, bool relu)
    : in_channels_(in_channels), out_channels_(out_channels), kernel_(kernel), relu_(relu) {
  if (in_channels <= 0 || out_channels <= 0)
    throw std::invalid_argument("SparseVotingConvolution: channel counts must be positive (got " +
                                std::to_string(in_channels) + " -> " +
                                std::to_string(out_channels) + ")");
  for (int k : {kernel.x, kernel.y, kernel.z})
    if (k <= 0 || k % 2 == 0 || k > 255)
      throw std::invalid_argument(
          "SparseVotingConvolution: kernel sizes must be odd and in [1, 255] (got " +
          std::to_string(kernel.x) + "x" + std::to_string(kernel.y) + "x" +
          std::to_string(kernel.z) + ")");
  weights_.assign(static_cast<std::size_t>(kernel.volume()) * in_channels * out_channels, 0.0f);
  biases_.assign(static_cast<std::size_t>(out_channels), 0.0f);
}

std::string scoreSearchProblem(const ScoreSearch& search) {
  if (search.stride >= 1 && search.stride <= 64 && search.stride_y >= 1 && search.stride_y <= 64 &&
      std::isfinite(search.margin) && search.margin >= 0.0f)
    return "";
  return "the score search needs strides in [1, 64] and a finite margin >= 0 (got stride " +
         std::to_string(search.stride) + ", margin " + std::to_string(search.margin) +
         ", stride_y " + std::to_string(search.stride_y) + ")";
}

ScoreSearch parseScoreSearch(const std::string& text) {
  std::vector<std::string> parts;
  for (std::size_t a = 0;;) {
    const std::size_t b = text.find(',', a);
    parts.push_back(text.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("'" + text + "' is not STRIDE,MARGIN[,STRIDE_Y]: " + why);
  };
  if (parts.size() < 2 || parts.size() > 3) throw bad("two or three numbers");
  const auto number = [&](const std::string& p) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(p, &used);
    } catch (const std::exception&) {
      throw bad("'" + p + "' is no number");
    }
    if (used != p.size()) throw bad("'" + p + "' is no number");
    return v;
  };
  const auto whole = [&](const std::string& p) {
    const double v = number(p);
    if (!(v >= 1.0 && v <= 64.0) || v != std::floor(v)) throw bad("strides are whole, 1 to 64");
    return static_cast<int>(v);
  };
  ScoreSearch s{whole(parts[0]), static_cast<float>(number(parts[1])),
                parts.size() == 3 ? whole(parts[2]) : 1};
  const std::string problem = scoreSearchProblem(s);
  if (!problem.empty()) throw bad(problem);
  return s;
}

namespace {
/// forwardScores()'s argument checks (both overloads).
void checkScoresCall(int channel, int channels, const ScoreSearch& search) {
  if (channel < 0 || channel >= channels)
    throw std::invalid_argument("SparseVotingConvolution::forwardScores: channel " +
                                std::to_string(channel) + " out of range");
  const std::string problem = scoreSearchProblem(search);
  if (!problem.empty())
    throw std::invalid_argument("SparseVotingConvolution::forwardScores: " + problem);
}
}  // namespace

const char* SparseVotingConvolution::kernelName() { return detail::voteKernelName(); }
void SparseVotingConvolution::forceGenericKernel(bool force) { detail::forceGenericKernel(force); }
void SparseVotingConvolution::setScoreBound(bool enabled) {
  g_score_bound.store(enabled ? 1 : 0, std::memory_order_relaxed);
}
bool SparseVotingConvolution::scoreBound() { return scoreBoundEnabled(); }

bool SparseVotingConvolution::shortVotes() const {
  const int lanes = kernel_.z * out_channels_;
  return detail::shortVoteKernel(detail::paddedLanes(lanes), lanes) !=
         detail::ShortVoteKernel::kNone;
}

void SparseVotingConvolution::clampBiases() {
  for (float& b : biases_) b = std::min(b, 0.0f);
}

void SparseVotingConvolution::forward(const SparseFeatureGrid& in, SparseFeatureGrid& out,
                                      LayerStats* stats) const {
  run(in, &out, nullptr, nullptr, 0.0f, 0, stats);
}

void SparseVotingConvolution::forward(const SparseFeatureGrid& in, InputMaps maps,
                                      SparseFeatureGrid& out, LayerStats* stats) const {
  run(in, &out, nullptr, nullptr, 0.0f, 0, stats, ScoreSearch(), &maps);
}

void SparseVotingConvolution::forwardTrain(const SparseFeatureGrid& in, SparseFeatureGrid& out,
                                           LayerCache& cache, LayerStats* stats) const {
  run(in, &out, &cache, nullptr, 0.0f, 0, stats);
}

std::vector<ScoredCell> SparseVotingConvolution::forwardScores(const SparseFeatureGrid& in,
                                                               float threshold, int channel,
                                                               LayerStats* stats,
                                                               const ScoreSearch& search) const {
  checkScoresCall(channel, out_channels_, search);
  std::vector<ScoredCell> scores;
  run(in, nullptr, nullptr, &scores, threshold, channel, stats, search);
  return scores;
}

std::vector<ScoredCell> SparseVotingConvolution::forwardScores(const SparseFeatureGrid& in,
                                                               InputMaps maps, float threshold,
                                                               int channel, LayerStats* stats,
                                                               const ScoreSearch& search) const {
  checkScoresCall(channel, out_channels_, search);
  std::vector<ScoredCell> scores;
  run(in, nullptr, nullptr, &scores, threshold, channel, stats, search, &maps);
  return scores;
}

void SparseVotingConvolution::run(const SparseFeatureGrid& in, SparseFeatureGrid* out,
                                  LayerCache* cache, std::vector<ScoredCell>* scores,
                                  float threshold, int channel, LayerStats* stats,
                                  const ScoreSearch& search, const InputMaps* maps) const {
  const double t0 = omp_get_wtime();
  if (maps) {
    if (maps->first < 0 || maps->first > in.channels() - in_channels_)
      throw std::invalid_argument(
          "SparseVotingConvolution::forward: maps [" + std::to_string(maps->first) + ", " +
          std::to_string(static_cast<long>(maps->first) + in_channels_) +
          ") do not lie within the input's " + std::to_string(in.channels()) + " channels");
  } else if (in.channels() != in_channels_) {
    throw std::invalid_argument("SparseVotingConvolution::forward: input has " +
                                std::to_string(in.channels()) + " channels, layer expects " +
                                std::to_string(in_channels_));
  }
  if (weights_.size() !=
          static_cast<std::size_t>(kernel_.volume()) * in_channels_ * out_channels_ ||
      biases_.size() != static_cast<std::size_t>(out_channels_))
    throw std::logic_error("SparseVotingConvolution::forward: weight or bias vector was resized");
  // The sorted input and the per-tile results live across calls of the calling thread (their
  // buffers keep their capacity): large fresh buffers cost page faults on every forward pass.
  static thread_local SortedInput si_pool;
  static thread_local std::vector<TileResult> res_pool;
  SortedInput& si = si_pool;
  const detail::VoteTileFn vote = detail::selectVoteTile();
  const bool nz_lists = detail::readsNonzeroLists(vote, kernel_.z * out_channels_);
  const float* feat = in.size() ? in.row(0) + (maps ? maps->first : 0) : nullptr;
  si.build(in.coords().data(), feat, in.size(), in_channels_,
           static_cast<std::size_t>(in.channels()), !nz_lists || cache != nullptr, nz_lists);
  if (!si.coords.empty() && (std::max(-si.xmin, si.xmax) + kernel_.x / 2 > kMaxCellCoord ||
                             std::max(-si.ymin, si.ymax) + kernel_.y / 2 > kMaxCellCoord ||
                             std::max(-si.zmin, si.zmax) + kernel_.z / 2 > kMaxCellCoord))
    throw std::out_of_range(
        "SparseVotingConvolution::forward: output cells would leave the coordinate range +-" +
        std::to_string(kMaxCellCoord));
  const Geometry g = Impl::geometry(*this, si);
  const detail::AlignedFloats wp = Impl::pack(*this, g);
  const detail::AlignedFloats wz = Impl::padFront(wp, g);
  const TileList tl = makeTiles(si, g);
  const int ntiles = static_cast<int>(tl.tiles.size());
  if (res_pool.size() < static_cast<std::size_t>(ntiles)) res_pool.resize(ntiles);
  std::vector<TileResult>& res = res_pool;
  const int cout = out_channels_;
  const bool relu = relu_;
  const bool want_cache = cache != nullptr;
  const float* bias = biases_.data();

  // Tiny inputs (training crops) run on the calling thread: a parallel region costs more than
  // the work, and trainers parallelise over the examples of a batch instead.
  // Scores only, when enabled: the columns that cannot exceed the threshold are not voted
  // (ScoreBound; with a ReLU every cell scores >= 0, so a negative threshold keeps them all).
  std::unique_ptr<detail::ScoreBound> bound;
  if (scores && scoreBoundEnabled() && (!relu || threshold >= 0.0f) && ntiles > 0) {
    bound = std::make_unique<detail::ScoreBound>(weights_.data(), biases_[channel], kernel_.x,
                                                 kernel_.y, kernel_.z, in_channels_, cout, channel,
                                                 scoreBoundBlocks(kernel_.x));
    std::vector<float> max_abs(in_channels_, 0.0f);
    if (nz_lists) {
      for (std::size_t e = 0; e < si.nonzero; ++e)
        max_abs[si.nz_c[e]] = std::max(max_abs[si.nz_c[e]], std::fabs(si.nz_v[e]));
    } else {
      for (std::size_t i = 0; i < si.f.size(); ++i)
        max_abs[i % in_channels_] = std::max(max_abs[i % in_channels_], std::fabs(si.f[i]));
    }
    bound->setScale(max_abs.data());
  }

  const bool parallel = ntiles >= 4 && si.coords.size() *
                                               static_cast<std::size_t>(kernel_.volume()) *
                                               in_channels_ * out_channels_ >=
                                           4000000;
  // Votes the tiles `tiles` into res[0, tiles.size()) (scores: the cells above thr); `live`, if
  // set, names the only output columns voted into.
  using LiveColumn = std::function<bool(int, int)>;
  // ys: the packed weights of a lattice in y (TileJob::wp_ys), or null.
  const auto voteTiles = [&](const std::vector<std::pair<int, int>>& tiles, const LiveColumn& live,
                             float thr, const detail::AlignedFloats* ys, int y_stride) {
    const int nt = static_cast<int>(tiles.size());
    if (res_pool.size() < tiles.size()) res_pool.resize(tiles.size());
    // One tile into res[t] (scores: the cells above thr), with the executing thread's buffers.
    const auto voteTile = [&](int t, TileScratch& s) {
      res[t].clear();
      if (!buildTile(si, g, tiles[t].first, tiles[t].second, s, live)) return;
      detail::TileJob job = makeJob(si, g, s, wp.data(), wz.empty() ? nullptr : wz.data());
      TileResult& r = res[t];
      const std::size_t voted = s.nvoted + s.ndropped;  // the columns left out included
      if (s.nslots == 0) {                              // every voted column left out by `live`
        r.voted = voted;
        return;
      }
      if (bound) {
        thread_local detail::ScoreBound::Scratch bs;
        const std::size_t kept = bound->pruneTile(job, s.columns.data(), s.omask.data(), s.words,
                                                  s.zt, thr, nz_lists, bs);
        r.scored = kept;
        if (kept == 0) {
          r.voted = voted;
          return;
        }
        job.pruned = kept < s.nvoted;
      } else {
        r.scored = s.nvoted;
      }
      const int x0 = tiles[t].first * g.T, y0 = tiles[t].second * g.T;
      if (live) {  // the coarse-to-fine score search's columns of this pass (ScoreSearch)
        job.pruned = job.pruned || s.ndropped > 0;
        if (ys) {
          job.y_stride = y_stride;
          job.y_origin = y0;
          job.ys_taps = (g.ky + y_stride - 1) / y_stride;
          job.wp_ys = ys->data();
        }
      }
      vote(job);
      const int zbase = s.zlo_in - g.K;
      std::int32_t local = 0;
      if (scores) {
        r.voted = voted;  // pruned columns included
        r.scores.reserve(s.nvoted / 4 + 16);
      } else {
        // Grown, never cleared: every value up to coords.size() * cout is written below.
        if (r.features.size() < s.nvoted * cout) r.features.resize(s.nvoted * cout);
        r.coords.reserve(s.nvoted);
      }
      float* fout = r.features.data();
      if (want_cache) {
        r.pre.reserve(s.nvoted * cout);
        r.kept.reserve(s.nvoted);
      }
      forEachVoted(g, s, [&](int tx, int ty, int zi, const float* v) {
        const CellCoord c{x0 + tx, y0 + ty, zbase + zi};
        if (want_cache)
          for (int o = 0; o < cout; ++o) r.pre.push_back(v[o] + bias[o]);
        if (scores) {
          float h = v[channel] + bias[channel];
          if (relu) h = std::max(h, 0.0f);
          if (h > thr) r.scores.push_back(ScoredCell{c, h});
          return;
        }
        ++r.voted;
        int nz = 0;
        if (relu) {
          for (int o = 0; o < cout; ++o) {
            const float h = std::max(v[o] + bias[o], 0.0f);
            nz += h != 0.0f;
            fout[o] = h;
          }
        } else {
          for (int o = 0; o < cout; ++o) {
            const float h = v[o] + bias[o];
            nz += h != 0.0f;
            fout[o] = h;
          }
        }
        if (!relu || nz > 0) {
          fout += cout;
          r.nnz += static_cast<std::uint64_t>(nz);
          r.coords.push_back(c);
          if (want_cache) r.kept.push_back(local++);
        } else if (want_cache) {
          r.kept.push_back(-1);
        }
      });
    };
    // Inside a parallel region of the caller (the detector runs its networks on the threads),
    // the tiles become tasks: a thread that has run out of networks of its own picks up the
    // tiles of the layers still running instead of waiting (same results: every tile writes
    // its own res[t]).  Otherwise the layer's own parallel region.
    if (parallel && omp_in_parallel() && omp_get_num_threads() > 1) {
#pragma omp taskloop grainsize(4) default(shared)
      for (int t = 0; t < nt; ++t) voteTile(t, tileScratch());
      return;
    }
#pragma omp parallel if (parallel)
    {
      TileScratch& s = tileScratch();
#pragma omp for schedule(dynamic, 1)
      for (int t = 0; t < nt; ++t) voteTile(t, s);
    }
  };
  // Coarse-to-fine score search (ScoreSearch): first only the columns on a lattice of the
  // stride, keeping their cells above threshold - margin as candidates.
  const int stride = scores ? search.stride : 1, stride_y = scores ? search.stride_y : 1;
  const auto on_lattice = [stride, stride_y](int x, int y) {
    return floorMod(x, stride) == 0 && floorMod(y, stride_y) == 0;
  };
  const bool coarse = stride > 1 || stride_y > 1;
  // The y lattice's packed weights (not for the short-vote kernel's padded copies: there the
  // lattice runs as plain pruned columns).
  detail::AlignedFloats wp_ys;
  if (coarse && stride_y > 1 && wz.empty()) {
    const int nq = (g.ky + stride_y - 1) / stride_y;
    const std::size_t tap = static_cast<std::size_t>(g.cin) * g.lanes;
    wp_ys = detail::AlignedFloats(static_cast<std::size_t>(g.kx) * stride_y * nq * tap, 0.0f);
    for (int dx = 0; dx < g.kx; ++dx)
      for (int r = 0; r < stride_y; ++r)
        for (int q = 0; q < nq && r + q * stride_y < g.ky; ++q)
          std::copy_n(
              wp.data() + (static_cast<std::size_t>(dx) * g.ky + r + q * stride_y) * tap, tap,
              wp_ys.data() + ((static_cast<std::size_t>(dx) * stride_y + r) * nq + q) * tap);
  }
  if (coarse)
    voteTiles(tl.tiles, on_lattice, threshold - search.margin, wp_ys.empty() ? nullptr : &wp_ys,
              stride_y);
  else
    voteTiles(tl.tiles, LiveColumn(), threshold, nullptr, 1);

  // Assemble in tile order.
  std::vector<std::size_t> off_out(ntiles + 1, 0), off_voted(ntiles + 1, 0), off_sc(ntiles + 1, 0);
  for (int t = 0; t < ntiles; ++t) {
    off_out[t + 1] = off_out[t] + res[t].coords.size();
    off_voted[t + 1] = off_voted[t] + res[t].voted;
    off_sc[t + 1] = off_sc[t] + res[t].scores.size();
  }
  const std::size_t n_out = off_out[ntiles], n_voted = off_voted[ntiles];
  std::uint64_t nnz = 0;
  if (scores) {
    scores->resize(off_sc[ntiles]);
#pragma omp parallel for schedule(dynamic, 16) if (parallel)
    for (int t = 0; t < ntiles; ++t)
      std::copy(res[t].scores.begin(), res[t].scores.end(), scores->begin() + off_sc[t]);
  }
  if (out) {
    for (int t = 0; t < ntiles; ++t) nnz += res[t].nnz;
    std::vector<CellCoord> coords(n_out);
    SparseFeatureGrid::FeatureMatrix feats(static_cast<Eigen::Index>(n_out), cout);
#pragma omp parallel for schedule(dynamic, 16) if (parallel)
    for (int t = 0; t < ntiles; ++t) {
      std::copy(res[t].coords.begin(), res[t].coords.end(), coords.begin() + off_out[t]);
      std::copy(res[t].features.begin(), res[t].features.begin() + res[t].coords.size() * cout,
                feats.data() + off_out[t] * static_cast<std::size_t>(cout));
    }
    out->reset(cout);
    out->setCellSize(in.cellSize());
    out->setYaw(in.yaw());
    out->assignUnique(std::move(coords), std::move(feats));
  }
  if (cache) {
    cache->cells_in = si.coords.size();
    cache->cells_voted = n_voted;
    cache->cells_out = n_out;
    cache->in_rows_total = static_cast<int>(in.size());
    cache->in_coords = si.coords;
    cache->in_features = si.f;
    cache->in_rows = si.rows;
    cache->pre_activation.resize(n_voted * cout);
    cache->voted_out.resize(n_voted);
    for (int t = 0; t < ntiles; ++t) {
      std::copy(res[t].pre.begin(), res[t].pre.end(),
                cache->pre_activation.begin() + off_voted[t] * cout);
      for (std::size_t k = 0; k < res[t].kept.size(); ++k)
        cache->voted_out[off_voted[t] + k] =
            res[t].kept[k] < 0 ? -1 : static_cast<std::int32_t>(off_out[t] + res[t].kept[k]);
    }
  }
  std::size_t cells_scored = n_voted;
  if (scores) {
    cells_scored = 0;
    for (int t = 0; t < ntiles; ++t) cells_scored += res[t].scored;
  }
  if (coarse) {
    // Then the columns off the lattice next to a candidate's column (within max(stride,
    // stride_y) - 1 in x and y), at the threshold; the candidates themselves count if above it.
    const int h = std::max(stride, stride_y) - 1;
    CellHashMap fine;
    std::vector<std::pair<int, int>> fine_tiles;
    fine.reserve(scores->size() * 8);
    for (const ScoredCell& c : *scores)
      for (int i = -h; i <= h; ++i)
        for (int j = -h; j <= h; ++j) {
          const int x = c.cell.x + i, y = c.cell.y + j;
          const auto n = static_cast<std::int64_t>(fine.size());
          if (on_lattice(x, y) || fine.insert(packColumn(x, y), n) != n) continue;  // seen
          fine_tiles.emplace_back(floorDiv(x, g.T), floorDiv(y, g.T));
        }
    std::sort(fine_tiles.begin(), fine_tiles.end());
    fine_tiles.erase(std::unique(fine_tiles.begin(), fine_tiles.end()), fine_tiles.end());
    std::vector<ScoredCell> found;
    for (const ScoredCell& c : *scores)
      if (c.score > threshold) found.push_back(c);
    voteTiles(
        fine_tiles, [&](int x, int y) { return fine.find(packColumn(x, y)) >= 0; }, threshold,
        nullptr, 1);
    for (std::size_t t = 0; t < fine_tiles.size(); ++t) {
      found.insert(found.end(), res[t].scores.begin(), res[t].scores.end());
      cells_scored += res[t].scored;
    }
    // forward()'s row order: by tile, then column, then z.
    const int T = g.T;
    const auto key = [T](const ScoredCell& c) {
      return std::make_tuple(floorDiv(c.cell.x, T), floorDiv(c.cell.y, T), c.cell.x, c.cell.y,
                             c.cell.z);
    };
    std::sort(found.begin(), found.end(),
              [&](const ScoredCell& a, const ScoredCell& b) { return key(a) < key(b); });
    *scores = std::move(found);
  }
  if (stats) {
    stats->cells_in = si.coords.size();
    stats->cells_voted = n_voted;
    stats->cells_scored = cells_scored;
    stats->cells_out = out ? n_out : scores->size();
    stats->multiply_adds = static_cast<std::uint64_t>(si.coords.size()) * kernel_.volume() *
                           in_channels_ * out_channels_;
    stats->multiply_adds_nonzero =
        static_cast<std::uint64_t>(si.nonzero) * kernel_.volume() * out_channels_;
    stats->fraction_nonzero =
        out ? (n_out ? static_cast<double>(nnz) / (static_cast<double>(n_out) * cout) : 0.0)
            : (n_voted ? static_cast<double>(scores->size()) / static_cast<double>(n_voted) : 0.0);
    stats->seconds = omp_get_wtime() - t0;
  }
}

void SparseVotingConvolution::backward(const LayerCache& cache, const std::vector<float>& grad_out,
                                       std::vector<float>* grad_in, std::vector<float>& grad_w,
                                       std::vector<float>& grad_b) const {
  const int cout = out_channels_, cin = in_channels_;
  if (grad_out.size() != cache.cells_out * static_cast<std::size_t>(cout))
    throw std::invalid_argument("SparseVotingConvolution::backward: grad_out has " +
                                std::to_string(grad_out.size()) + " values, expected " +
                                std::to_string(cache.cells_out * cout));
  if (cache.pre_activation.size() != cache.cells_voted * static_cast<std::size_t>(cout) ||
      cache.in_features.size() != cache.cells_in * static_cast<std::size_t>(cin))
    throw std::invalid_argument(
        "SparseVotingConvolution::backward: cache does not match the layer");
  if (grad_w.empty()) grad_w.assign(weights_.size(), 0.0f);
  if (grad_b.empty()) grad_b.assign(biases_.size(), 0.0f);
  if (grad_w.size() != weights_.size() || grad_b.size() != biases_.size())
    throw std::invalid_argument(
        "SparseVotingConvolution::backward: gradient buffers have the wrong size");

  SortedInput si;
  // backTileGeneric() reads the dense features only.
  si.build(cache.in_coords.data(), cache.in_features.data(), cache.in_coords.size(), cin,
           static_cast<std::size_t>(cin), true, false);
  if (si.coords.size() != cache.cells_in)
    throw std::invalid_argument("SparseVotingConvolution::backward: corrupt cache");
  const Geometry g = Impl::geometry(*this, si);
  const detail::AlignedFloats wp = Impl::pack(*this, g);
  std::vector<float> gwp(wp.size(), 0.0f);
  std::vector<float> gin(si.f.size(), 0.0f);
  const TileList tl = makeTiles(si, g);
  TileScratch s;
  std::size_t voted = 0;
  for (const auto& tile : tl.tiles) {
    if (!buildTile(si, g, tile.first, tile.second, s)) continue;
    // Fill the output columns with dLoss/dz of the voted cells, in emission order.
    forEachVoted(g, s, [&](int, int, int, float* dz) {
      if (voted >= cache.cells_voted)
        throw std::invalid_argument(
            "SparseVotingConvolution::backward: cache does not match the layer");
      const std::int32_t row = cache.voted_out[voted];
      const float* z = &cache.pre_activation[voted * cout];
      for (int o = 0; o < cout; ++o) {
        float d = row < 0 ? 0.0f : grad_out[static_cast<std::size_t>(row) * cout + o];
        if (relu_ && !(z[o] > 0.0f)) d = 0.0f;
        dz[o] = d;
        grad_b[o] += d;
      }
      ++voted;
    });
    detail::TileJob j = makeJob(si, g, s, wp.data(), nullptr);
    j.grad_wp = gwp.data();
    j.grad_in = gin.data();
    detail::backTileGeneric(j);
  }
  if (voted != cache.cells_voted)
    throw std::invalid_argument(
        "SparseVotingConvolution::backward: cache does not match the layer");
  for (int dx = 0; dx < g.kx; ++dx)
    for (int dy = 0; dy < g.ky; ++dy)
      for (int dz = 0; dz < g.kz; ++dz)
        for (int c = 0; c < cin; ++c)
          for (int o = 0; o < cout; ++o) {
            const int m = g.kz - 1 - dz;
            grad_w[((static_cast<std::size_t>(dx) * g.ky + dy) * g.kz + dz) * cin * cout +
                   c * cout + o] +=
                gwp[((static_cast<std::size_t>(dx) * g.ky + dy) * cin + c) * g.lanes + m * cout +
                    o];
          }
  if (grad_in) {
    grad_in->assign(static_cast<std::size_t>(cache.in_rows_total) * cin, 0.0f);
    for (std::size_t k = 0; k < si.coords.size(); ++k) {
      // si was built from the cache (already sorted): si.rows[k] indexes the cache arrays.
      const std::int32_t row = cache.in_rows[si.rows[k]];
      for (int c = 0; c < cin; ++c)
        (*grad_in)[static_cast<std::size_t>(row) * cin + c] += gin[k * cin + c];
    }
  }
}

namespace {
/// Calls fn(tap, row) for every occupied (non-zero) input cell in the receptive field of p,
/// tap = ((dx * ky + dy) * kz + dz).
template <class Fn>
void forEachInputOf(const SparseFeatureGrid& in, const KernelSize& k, const CellCoord& p,
                    const std::vector<char>& active, Fn&& fn) {
  const int I = k.x / 2, J = k.y / 2, K = k.z / 2;
  if (in.size() <= static_cast<std::size_t>(k.volume())) {
    for (std::size_t r = 0; r < in.size(); ++r) {
      if (!active[r]) continue;
      const CellCoord& q = in.coord(r);
      const int dx = q.x - p.x + I, dy = q.y - p.y + J, dz = q.z - p.z + K;
      if (dx < 0 || dy < 0 || dz < 0 || dx >= k.x || dy >= k.y || dz >= k.z) continue;
      fn((dx * k.y + dy) * k.z + dz, r);
    }
    return;
  }
  for (int dx = 0; dx < k.x; ++dx)
    for (int dy = 0; dy < k.y; ++dy)
      for (int dz = 0; dz < k.z; ++dz) {
        const std::int64_t r = in.find(CellCoord{p.x + dx - I, p.y + dy - J, p.z + dz - K});
        if (r >= 0 && active[static_cast<std::size_t>(r)])
          fn((dx * k.y + dy) * k.z + dz, static_cast<std::size_t>(r));
      }
}

std::vector<char> activeRows(const SparseFeatureGrid& in) {
  std::vector<char> a(in.size(), 0);
  for (std::size_t r = 0; r < in.size(); ++r)
    for (int c = 0; c < in.channels() && !a[r]; ++c) a[r] = in.row(r)[c] != 0.0f;
  return a;
}
}  // namespace

std::vector<float> SparseVotingConvolution::forwardAt(const SparseFeatureGrid& in,
                                                      const std::vector<CellCoord>& cells,
                                                      std::vector<char>* voted) const {
  if (in.channels() != in_channels_)
    throw std::invalid_argument("SparseVotingConvolution::forwardAt: input has " +
                                std::to_string(in.channels()) + " channels, layer expects " +
                                std::to_string(in_channels_));
  const int cin = in_channels_, cout = out_channels_;
  const std::vector<char> active = activeRows(in);
  std::vector<float> out(cells.size() * cout);
  if (voted) voted->assign(cells.size(), 0);
  std::vector<double> acc(cout);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::fill(acc.begin(), acc.end(), 0.0);
    bool any = false;
    forEachInputOf(in, kernel_, cells[i], active, [&](int tap, std::size_t r) {
      any = true;
      const float* h = in.row(r);
      const float* w = &weights_[static_cast<std::size_t>(tap) * cin * cout];
      for (int c = 0; c < cin; ++c)
        for (int o = 0; o < cout; ++o) acc[o] += static_cast<double>(h[c]) * w[c * cout + o];
    });
    if (voted) (*voted)[i] = any ? 1 : 0;
    for (int o = 0; o < cout; ++o) {
      float v = static_cast<float>(acc[o]) + biases_[o];
      if (relu_) v = std::max(v, 0.0f);
      out[i * cout + o] = v;
    }
  }
  return out;
}

void SparseVotingConvolution::backwardAt(const SparseFeatureGrid& in,
                                         const std::vector<CellCoord>& cells,
                                         const std::vector<float>& grad_out,
                                         std::vector<float>* grad_in, std::vector<float>& grad_w,
                                         std::vector<float>& grad_b) const {
  const int cin = in_channels_, cout = out_channels_;
  if (grad_out.size() != cells.size() * static_cast<std::size_t>(cout))
    throw std::invalid_argument("SparseVotingConvolution::backwardAt: grad_out has " +
                                std::to_string(grad_out.size()) + " values, expected " +
                                std::to_string(cells.size() * cout));
  if (grad_w.empty()) grad_w.assign(weights_.size(), 0.0f);
  if (grad_b.empty()) grad_b.assign(biases_.size(), 0.0f);
  if (grad_w.size() != weights_.size() || grad_b.size() != biases_.size())
    throw std::invalid_argument(
        "SparseVotingConvolution::backwardAt: gradient buffers have the wrong size");
  if (grad_in) grad_in->assign(in.size() * static_cast<std::size_t>(cin), 0.0f);
  std::vector<float> z;
  if (relu_) z = forwardAt(in, cells);  // h > 0 <=> z > 0
  const std::vector<char> active = activeRows(in);
  std::vector<float> dz(cout);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    bool nonzero = false;
    for (int o = 0; o < cout; ++o) {
      float d = grad_out[i * cout + o];
      if (relu_ && !(z[i * cout + o] > 0.0f)) d = 0.0f;
      dz[o] = d;
      grad_b[o] += d;
      nonzero |= d != 0.0f;
    }
    if (!nonzero) continue;
    forEachInputOf(in, kernel_, cells[i], active, [&](int tap, std::size_t r) {
      const float* h = in.row(r);
      const std::size_t wo = static_cast<std::size_t>(tap) * cin * cout;
      for (int c = 0; c < cin; ++c) {
        float gi = 0.0f;
        for (int o = 0; o < cout; ++o) {
          grad_w[wo + c * cout + o] += h[c] * dz[o];
          gi += weights_[wo + c * cout + o] * dz[o];
        }
        if (grad_in) (*grad_in)[r * cin + c] += gi;
      }
    });
  }
}

float SparseVotingConvolution::l1Penalty(const LayerCache& cache, float lambda,
                                         std::vector<float>& grad_out) const {
  const int cout = out_channels_;
  if (grad_out.empty()) grad_out.assign(cache.cells_out * cout, 0.0f);
  if (grad_out.size() != cache.cells_out * static_cast<std::size_t>(cout))
    throw std::invalid_argument("SparseVotingConvolution::l1Penalty: grad_out has the wrong size");
  if (cache.cells_voted == 0 || lambda == 0.0f) return 0.0f;
  const double scale = static_cast<double>(lambda) / static_cast<double>(cache.cells_voted);
  double sum = 0.0;
  for (std::size_t v = 0; v < cache.cells_voted; ++v) {
    const std::int32_t row = cache.voted_out[v];
    if (row < 0) continue;
    for (int o = 0; o < cout; ++o) {
      float h = cache.pre_activation[v * cout + o];
      if (relu_) h = std::max(h, 0.0f);
      sum += std::fabs(h);
      const float sg = h > 0.0f ? 1.0f : (h < 0.0f ? -1.0f : 0.0f);
      grad_out[static_cast<std::size_t>(row) * cout + o] += static_cast<float>(scale) * sg;
    }
  }
  return static_cast<float>(scale * sum);
}

std::vector<ScoredCell> thresholdScores(const SparseFeatureGrid& grid, int channel,
                                        float threshold) {
  if (channel < 0 || channel >= grid.channels())
    throw std::invalid_argument("thresholdScores: channel " + std::to_string(channel) +
                                " out of range for a grid with " + std::to_string(grid.channels()) +
                                " channels");
  std::vector<ScoredCell> r;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const float s = grid.row(i)[channel];
    if (s > threshold) r.push_back(ScoredCell{grid.coord(i), s});
  }
  return r;
}

}  // namespace pcl_vote3deep
