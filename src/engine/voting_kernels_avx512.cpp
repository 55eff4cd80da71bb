// AVX-512 voting kernels.  This translation unit alone is compiled with -mavx512f/-mavx512vl
// (see CMakeLists.txt); it includes no Eigen/PCL headers and is only called after a run-time
// CPU check (selectVoteTile()).  Three kernels:
//  - short votes (kz * Cout <= 13 lanes, e.g. the final 1-map layer): one FMA per non-zero input
//    feature and tap, either with the weights shifted by unaligned loads from zero-padded copies
//    (wz; voteColumnNarrow(), votes of up to 7 lanes) or with aligned loads and one lane permute
//    per cell and tap (voteColumnShift(), 8 lanes and more: the car's 23x9x9 score layer);
//  - otherwise each input cell's vote vector -- kz * Cout lanes, padded to a multiple of 16 --
//    is sum_c h[c] * wp[c][:]; the votes of one input column for one tap are summed in
//    registers and added to the output column's dense z array (voteColumnGroup()).
#include <immintrin.h>

#include <algorithm>

#include "voting_kernels.h"
#include "voting_tile_loop.h"

#ifndef VOTE3DEEP_G1
#define VOTE3DEEP_G1 2
#endif
#ifndef VOTE3DEEP_G2
#define VOTE3DEEP_G2 1
#endif

namespace pcl_vote3deep {
namespace detail {
namespace {

/// Lane permutations that place a 16-lane vector at a shift s in [0, 16) of a 32-lane window:
/// lo = lanes [0, 16) of the shifted vector, hi = lanes [16, 32).
struct ShiftTables {
  alignas(64) std::int32_t lo[16][16];
  alignas(64) std::int32_t hi[16][16];
  ShiftTables() {
    for (int s = 0; s < 16; ++s)
      for (int i = 0; i < 16; ++i) {
        lo[s][i] = i >= s ? 16 + (i - s) : 0;  // permutex2var(zero, idx, v)
        hi[s][i] = i < s ? 16 + i - s : 16;    // permutex2var(v, idx, zero)
      }
  }
};
const ShiftTables& shiftTables() {
  static const ShiftTables t;
  return t;
}

/// Votes of the cells [r0, r1) of one input column for the G taps (dx, dy .. dy + G - 1): every
/// cell's vote vectors (sum_c h[c] * wp[dy][c][:]) are placed by lane
/// permutes into sliding register windows (NV + 1 registers per tap) and each window is added to
/// its output column once per 16 lanes -- no re-reading of recent unaligned stores, and the
/// scalar work per cell is shared by the G taps (same z offsets).
template <int NV, int G, int CIN>
inline void voteColumnGroup(const TileJob& j, std::int32_t r0, std::int32_t r1, const float* w0,
                            float* const* cols, const ShiftTables& st) {
  constexpr int lanes = NV * 16;
  const int cin = CIN > 0 ? CIN : j.cin;
  const int cout = j.cout, zlo = j.zlo;
  const int tap_stride = cin * lanes;
  const __m512 zero = _mm512_setzero_ps();
  // Small known shapes keep the taps' weights in registers across the column's cells.
  constexpr bool kRegW = CIN > 0 && G * CIN * NV <= 16;
  __m512 W[kRegW ? G * CIN * NV : 1];
  if constexpr (kRegW)
    for (int g = 0; g < G; ++g)
      for (int c = 0; c < CIN; ++c)
        for (int k = 0; k < NV; ++k)
          W[(g * CIN + c) * NV + k] = _mm512_loadu_ps(w0 + g * tap_stride + c * lanes + k * 16);
  int base = (j.in_z[r0] - zlo) * cout;
  __m512 win[G][NV + 1];
  for (int g = 0; g < G; ++g)
    for (int k = 0; k <= NV; ++k) win[g][k] = zero;
  for (std::int32_t r = r0; r < r1; ++r) {
    int d = (j.in_z[r] - zlo) * cout - base;
    while (d >= 16) {
      for (int g = 0; g < G; ++g) {
        float* a = cols[g] + base;
        _mm512_storeu_ps(a, _mm512_add_ps(_mm512_loadu_ps(a), win[g][0]));
        for (int k = 0; k < NV; ++k) win[g][k] = win[g][k + 1];
        win[g][NV] = zero;
      }
      base += 16;
      d -= 16;
    }
    const float* h = j.in_f + static_cast<std::size_t>(r) * cin;
    __m512 v[G][NV];
    for (int g = 0; g < G; ++g)
      for (int k = 0; k < NV; ++k) v[g][k] = zero;
    if constexpr (kRegW) {
      for (int c = 0; c < CIN; ++c) {
        const __m512 hb = _mm512_set1_ps(h[c]);
        for (int g = 0; g < G; ++g)
          for (int k = 0; k < NV; ++k)
            v[g][k] = _mm512_fmadd_ps(hb, W[(g * CIN + c) * NV + k], v[g][k]);
      }
    } else {
      for (int c = 0; c < cin; ++c) {
        const __m512 hb = _mm512_set1_ps(h[c]);
        for (int g = 0; g < G; ++g)
          for (int k = 0; k < NV; ++k)
            v[g][k] = _mm512_fmadd_ps(hb, _mm512_loadu_ps(w0 + g * tap_stride + c * lanes + k * 16),
                                      v[g][k]);
      }
    }
    const __m512i lo = _mm512_load_si512(st.lo[d]);
    const __m512i hi = _mm512_load_si512(st.hi[d]);
    for (int g = 0; g < G; ++g)
      for (int k = 0; k < NV; ++k) {
        win[g][k] = _mm512_add_ps(win[g][k], _mm512_permutex2var_ps(zero, lo, v[g][k]));
        win[g][k + 1] = _mm512_add_ps(win[g][k + 1], _mm512_permutex2var_ps(v[g][k], hi, zero));
      }
  }
  for (int g = 0; g < G; ++g)
    for (int k = 0; k <= NV; ++k) {
      float* a = cols[g] + base + 16 * k;
      _mm512_storeu_ps(a, _mm512_add_ps(_mm512_loadu_ps(a), win[g][k]));
    }
}

/// Short vote vectors (kz * Cout = L lanes, e.g. the final 1-map layer: L = kz), R registers
/// per tap (narrowRegisters()): votes of the cells [r0, r1) of one input column for the G taps
/// (dx, dy .. dy + G - 1).  The column's flat list of non-zero features is cut into segments: a
/// segment starts at a cell whose votes begin at offset `base` of the output column and holds
/// the following cells whose votes begin before base + span, span = 16 R + 1 - L, so that all
/// its votes fall in lanes [base, base + 16 R).  Those are summed in registers (R per tap and
/// parity) as R FMAs per non-zero feature and tap, with the zero-padded weights loaded shifted
/// by offset - base (wz): no permutes, zero channels cost nothing, and no inner loop of
/// variable length per cell.  Each segment ends with one add of 16 R lanes per tap.
template <int G, int R>
inline void voteColumnNarrow(const TileJob& j, std::int32_t r0, std::int32_t r1, const float* wz0,
                             float* const* cols) {
  const int cout = j.cout, zlo = j.zlo;
  const int span = 16 * R + 1 - j.kz * cout;
  constexpr std::size_t kBlock = 32 * R;  // floats per tap and channel in wz
  const std::size_t tap_stride = static_cast<std::size_t>(j.cin) * kBlock;
  const std::int32_t *ez = j.nz_z, *ec = j.nz_c;
  const float* ev = j.nz_v;
  const std::int32_t e1 = j.nz_start[r1];
  for (std::int32_t e = j.nz_start[r0]; e < e1;) {
    const int base = (ez[e] - zlo) * cout;
    const int zend = zlo + (base + span + cout - 1) / cout;  // cells at z < zend fit
    // Weights of entry q, shifted to its cell's offset.
    auto weights = [&](std::int32_t q) {
      return wz0 + (16 * R + base - (ez[q] - zlo) * cout) + std::size_t(ec[q]) * kBlock;
    };
    __m512 a0[G][R], a1[G][R];  // even / odd entries (two FMA chains per register)
    for (int g = 0; g < G; ++g)
      for (int k = 0; k < R; ++k) a0[g][k] = a1[g][k] = _mm512_setzero_ps();
    for (; e + 1 < e1 && ez[e + 1] < zend; e += 2) {
      const float *w0 = weights(e), *w1 = weights(e + 1);
      const __m512 h0 = _mm512_set1_ps(ev[e]), h1 = _mm512_set1_ps(ev[e + 1]);
      for (int g = 0; g < G; ++g)
        for (int k = 0; k < R; ++k) {
          a0[g][k] = _mm512_fmadd_ps(h0, _mm512_loadu_ps(w0 + g * tap_stride + 16 * k), a0[g][k]);
          a1[g][k] = _mm512_fmadd_ps(h1, _mm512_loadu_ps(w1 + g * tap_stride + 16 * k), a1[g][k]);
        }
    }
    if (e < e1 && ez[e] < zend) {
      const float* w0 = weights(e);
      const __m512 h0 = _mm512_set1_ps(ev[e]);
      for (int g = 0; g < G; ++g)
        for (int k = 0; k < R; ++k)
          a0[g][k] = _mm512_fmadd_ps(h0, _mm512_loadu_ps(w0 + g * tap_stride + 16 * k), a0[g][k]);
      ++e;
    }
    for (int g = 0; g < G; ++g)
      for (int k = 0; k < R; ++k) {
        float* a = cols[g] + base + 16 * k;
        _mm512_storeu_ps(a, _mm512_add_ps(_mm512_loadu_ps(a), _mm512_add_ps(a0[g][k], a1[g][k])));
      }
  }
}

/// Lane permutations for voteColumnShift(): idx[d] moves lane i - d to lane i (lanes below d
/// are masked to zero).
struct ShiftIndex {
  alignas(64) std::int32_t idx[16][16];
  ShiftIndex() {
    for (int d = 0; d < 16; ++d)
      for (int i = 0; i < 16; ++i) idx[d][i] = i >= d ? i - d : 15;
  }
};
const ShiftIndex& shiftIndex() {
  static const ShiftIndex t;
  return t;
}

/// Short vote vectors (kz * Cout = L <= 16 lanes in one register), the alternative to
/// voteColumnNarrow(): segments as there (votes within 16 lanes of `base`), but each cell's vote
/// is summed unshifted -- one aligned load and one FMA per non-zero feature and tap -- and then
/// placed by one lane permute per cell and tap.  Loads never straddle cache lines (wp is 64-byte
/// aligned, 16 floats per tap and channel).
template <int G>
inline void voteColumnShift(const TileJob& j, std::int32_t r0, std::int32_t r1, const float* w0,
                            float* const* cols, const ShiftIndex& si) {
  const int cout = j.cout, zlo = j.zlo;
  const int span = 17 - j.kz * cout;
  const std::size_t tap_stride = static_cast<std::size_t>(j.cin) * 16;
  const std::int32_t *ez = j.nz_z, *ec = j.nz_c;
  const float* ev = j.nz_v;
  const std::int32_t e1 = j.nz_start[r1];
  // v[g] += the entries of the cell at e (same z), unshifted; advances e past the cell.
  auto cellVotes = [&](std::int32_t& e, __m512* v) {
    const int z = ez[e];
    do {
      const __m512 hb = _mm512_set1_ps(ev[e]);
      const float* w = w0 + static_cast<std::size_t>(ec[e]) * 16;
      for (int g = 0; g < G; ++g)
        v[g] = _mm512_fmadd_ps(hb, _mm512_load_ps(w + g * tap_stride), v[g]);
      ++e;
    } while (e < e1 && ez[e] == z);
  };
  for (std::int32_t e = j.nz_start[r0]; e < e1;) {
    const int base = (ez[e] - zlo) * cout;
    // The segment's first cell sits at the window's start: no permute.
    __m512 acc[G];
    for (int g = 0; g < G; ++g) acc[g] = _mm512_setzero_ps();
    cellVotes(e, acc);
    while (e < e1) {
      const int d = (ez[e] - zlo) * cout - base;
      if (d >= span) break;
      __m512 v[G];
      for (int g = 0; g < G; ++g) v[g] = _mm512_setzero_ps();
      cellVotes(e, v);
      const __m512i idx = _mm512_load_si512(si.idx[d]);
      const __mmask16 keep = static_cast<__mmask16>(0xFFFFu << d);
      for (int g = 0; g < G; ++g)
        acc[g] = _mm512_add_ps(acc[g], _mm512_maskz_permutexvar_ps(keep, idx, v[g]));
    }
    for (int g = 0; g < G; ++g) {
      float* a = cols[g] + base;
      _mm512_storeu_ps(a, _mm512_add_ps(_mm512_loadu_ps(a), acc[g]));
    }
  }
}

using ShiftGroupFn = void (*)(const TileJob&, std::int32_t, std::int32_t, const float*,
                              float* const*, const ShiftIndex&);

/// Calls group(G, r0, r1, wp_dx, dy, cols) for every non-empty input column of the tile and tap
/// row dx (traverseTileColumns()), its taps dy0..dy1 split evenly into passes of G <= kMaxG taps
/// starting at dy; cols[g] is the output column of tap dy + g.
template <int kMaxG, class Group>
inline void traverseTapGroups(const TileJob& j, Group&& group) {
  traverseTileColumns(j, [&](std::int32_t r0, std::int32_t r1, const float* wp_dx, int dy0, int dy1,
                             float* const* col_row) {
    const int taps = dy1 - dy0 + 1;
    const int passes = (taps + kMaxG - 1) / kMaxG;
    float* cols[kMaxG];
    for (int p = 0, dy = dy0; p < passes; ++p) {
      const int G = (dy1 + 1 - dy + (passes - p) - 1) / (passes - p);  // even split, <= kMaxG
      for (int g = 0; g < G; ++g) cols[g] = col_row[-(dy + g)];
      group(G, r0, r1, wp_dx, dy, cols);
      dy += G;
    }
  });
}

void voteShift(const TileJob& j) {
  static constexpr ShiftGroupFn kGroup[9] = {
      voteColumnShift<1>, voteColumnShift<2>, voteColumnShift<3>,
      voteColumnShift<4>, voteColumnShift<5>, voteColumnShift<6>,
      voteColumnShift<7>, voteColumnShift<8>, voteColumnShift<9>};
  const std::size_t tap_stride = static_cast<std::size_t>(j.cin) * 16;
  const ShiftIndex& si = shiftIndex();
  traverseTapGroups<9>(
      j, [&](int G, std::int32_t r0, std::int32_t r1, const float* wp_dx, int dy,
             float* const* cols) { kGroup[G - 1](j, r0, r1, wp_dx + dy * tap_stride, cols, si); });
}

/// Most registers per parity voteColumnNarrow() uses (G * R, two sets of them + temporaries).
constexpr int kNarrowMaxRegs = 9;

using NarrowGroupFn = void (*)(const TileJob&, std::int32_t, std::int32_t, const float*,
                               float* const*);
/// voteColumnNarrow<G, R>, G clamped to the register budget (larger G are never called).
template <int G, int R>
constexpr NarrowGroupFn narrowGroup() {
  return voteColumnNarrow<std::min(G, kNarrowMaxRegs / R), R>;
}

template <int R>
void voteNarrow(const TileJob& j) {
  static constexpr NarrowGroupFn kGroup[9] = {
      narrowGroup<1, R>(), narrowGroup<2, R>(), narrowGroup<3, R>(),
      narrowGroup<4, R>(), narrowGroup<5, R>(), narrowGroup<6, R>(),
      narrowGroup<7, R>(), narrowGroup<8, R>(), narrowGroup<9, R>()};
  const std::size_t tap_stride = static_cast<std::size_t>(j.cin) * 32 * R;
  traverseTapGroups<kNarrowMaxRegs / R>(j, [&](int G, std::int32_t r0, std::int32_t r1,
                                               const float* wp_dx, int dy, float* const* cols) {
    // wp_dx points into wp (lanes floats per tap and channel); wz has 32 R per tap and channel.
    const float* wz_dx = j.wz + static_cast<std::size_t>(wp_dx - j.wp) / j.lanes * (32 * R);
    kGroup[G - 1](j, r0, r1, wz_dx + dy * tap_stride, cols);
  });
}

template <int NV, int CIN>
void voteT(const TileJob& j) {
  constexpr int lanes = NV * 16;
  const int tap_stride = j.cin * lanes;
  const ShiftTables& st = shiftTables();
  constexpr int G = NV == 1 ? VOTE3DEEP_G1 : (NV == 2 ? VOTE3DEEP_G2 : 1);
  traverseTileColumns(j, [&](std::int32_t r0, std::int32_t r1, const float* wp_dx, int dy0, int dy1,
                             float* const* col_row) {
    int dy = dy0;
    float* cols[G];
    for (; dy + G - 1 <= dy1; dy += G) {
      for (int g = 0; g < G; ++g) cols[g] = col_row[-(dy + g)];
      voteColumnGroup<NV, G, CIN>(j, r0, r1, wp_dx + static_cast<std::size_t>(dy) * tap_stride,
                                  cols, st);
    }
    for (; dy <= dy1; ++dy) {
      cols[0] = col_row[-dy];
      voteColumnGroup<NV, 1, CIN>(j, r0, r1, wp_dx + static_cast<std::size_t>(dy) * tap_stride,
                                  cols, st);
    }
  });
}

}  // namespace

void voteTileAvx512(const TileJob& j) {
  switch (j.lanes / 16) {
    case 1:
      switch (shortVoteKernel(j.lanes, j.kz * j.cout)) {
        case ShortVoteKernel::kShift:
          return voteShift(j);
        case ShortVoteKernel::kNarrow:
          if (j.wz) return voteNarrow<1>(j);
          break;
        case ShortVoteKernel::kNone:
          break;
      }
      return j.cin == 8 ? voteT<1, 8>(j) : voteT<1, 0>(j);
    case 2:
      return j.cin == 8 ? voteT<2, 8>(j) : (j.cin == 6 ? voteT<2, 6>(j) : voteT<2, 0>(j));
    case 3:
      return voteT<3, 0>(j);
    case 4:
      return voteT<4, 0>(j);
    case 5:
      return voteT<5, 0>(j);
    case 6:
      return voteT<6, 0>(j);
    default:
      return voteTileGeneric(j);
  }
}

}  // namespace detail
}  // namespace pcl_vote3deep
