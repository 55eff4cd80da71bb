// Internal: the voting inner loops of SparseVotingConvolution, over one output tile.  Raw
// pointers only (no Eigen, no PCL), so that an AVX-512 copy can be compiled in its own
// translation unit and chosen at run time (the default build stays baseline x86-64).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

namespace pcl_vote3deep {
namespace detail {

/// Allocator of 64-byte aligned storage: packed weights start on a cache line, so that the
/// kernels' 16-float loads at multiples of 16 floats never straddle two lines.
template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + 63) / 64 * 64;
    void* p = std::aligned_alloc(64, bytes == 0 ? 64 : bytes);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const AlignedAllocator<U>&) const {
    return false;
  }
};
using AlignedFloats = std::vector<float, AlignedAllocator<float>>;

/// One tile of the voting loop.  The tile's output columns are (tx, ty), 0 <= tx < tile_x,
/// 0 <= ty < tile_y; its input window is window_x x window_y columns (tile + kernel - 1), whose
/// column (wx, wy) feeds output column (wx - dx, wy - dy) through kernel tap column (dx, dy).
/// Output column pointers point at dense z arrays of `cout` floats per z, with `lanes` floats of
/// padding, indexed by (z - zlo) * cout.
struct TileJob {
  int kx = 1, ky = 1;
  int tile_x = 1, tile_y = 1, window_y = 1;
  int cin = 1, cout = 1;
  int lanes = 16;                        ///< padded vote length (kz * cout rounded up to 16)
  const std::int32_t* window = nullptr;  ///< window_x * window_y column ids, -1 if empty
  /// The non-empty window columns, row by row: row wx holds entries [row_start[wx],
  /// row_start[wx + 1]), entry k is column row_col[k] at window y row_wy[k] (increasing).
  const std::int32_t* row_start = nullptr;
  const std::int32_t* row_wy = nullptr;
  const std::int32_t* row_col = nullptr;
  const std::int32_t* col_start = nullptr;
  const std::int32_t* col_count = nullptr;
  const std::int32_t* in_z = nullptr;  ///< z of each sorted input cell
  const float* in_f = nullptr;         ///< features of each sorted input cell (cin each)
  /// The non-zero features of the sorted input cells, as one flat list in cell order (then
  /// channel order): cell r owns entries [nz_start[r], nz_start[r + 1]); entry e is the value
  /// nz_v[e] of channel nz_c[e] of a cell at z = nz_z[e].
  const std::int32_t* nz_start = nullptr;
  const std::int32_t* nz_z = nullptr;
  const std::int32_t* nz_c = nullptr;
  const float* nz_v = nullptr;
  int zlo = 0;  ///< min input z of the window: a cell at z votes from column index (z - zlo) * cout
  int kz = 1;
  /// Packed weights: wp[((dx * ky + dy) * cin + c) * lanes + m * cout + o] = w(dx, dy, kz-1-m, c,
  /// o)
  const float* wp = nullptr;
  /// Zero-padded weights for the AVX-512 short-vote kernel (null if not built): per tap and
  /// channel a block of 32 * R floats, the lanes floats of wp at 16 * R and zeros around, so
  /// that R unaligned 16-lane loads at 16 * R - s (+ 16 k) are the vote vector shifted up by s
  /// lanes (tap = dx * ky + dy), R = narrowRegisters(lanes, kz * cout).
  const float* wz = nullptr;
  float* const* columns = nullptr;  ///< tile_x * tile_y output column pointers
  /// Some voted columns are null (pruned by ScoreBound): their taps are skipped.
  bool pruned = false;
  /// A lattice in y (the score search's first pass, ScoreSearch::stride_y): only the output
  /// columns of y = 0 (mod y_stride) are live (y_origin: the tile's first output y).  The taps
  /// of one input column that reach them share a residue r = (y_origin + wy) mod y_stride, and
  /// wp_ys holds them packed: wp_ys[((dx * y_stride + r) * ys_taps + q) * cin * lanes + ...] =
  /// the weights of tap (dx, r + q * y_stride), so that they stay one run of taps for the
  /// kernels.  Not with wz (the short-vote kernel's padded copies index by wp's layout).
  int y_stride = 1, y_origin = 0, ys_taps = 0;
  const float* wp_ys = nullptr;
  float* grad_wp = nullptr;  ///< backward only: same layout as wp
  float* grad_in = nullptr;  ///< backward only: per sorted input cell, cin each
};

/// The AVX-512 kernel for short votes (vote_lanes = kz * Cout of at most 13, padded to lanes =
/// 16; one FMA per non-zero input feature and tap), or kNone where the general kernels run:
///  - kNarrow (votes of up to 7 lanes): weights loaded pre-shifted from zero-padded copies
///    (TileJob::wz, one register per tap: narrowRegisters());
///  - kShift (8-13 lanes, the car's 23x9x9 score layer): aligned loads and one lane permute per
///    cell and tap.  It beats kNarrow on the car's 9-lane votes, while kNarrow stays ahead on
///    7-lane votes (the pedestrian's 3x1x7 network): shorter votes fit more cells into one
///    segment, which favours kNarrow (docs/engine.md, "How it is fast").
/// Below a span of 17 - vote_lanes = 4 lanes a run of adjacent cells flushes nearly every cell,
/// and the permute kernel of the general case is faster.  R = 3 for 32-lane votes (3x3x3 8->8 on
/// sparse input) is not used: it is correct but no faster than the permute kernel.
/// TileJob::lanes of a layer whose votes are vote_lanes = kz * Cout long: padded to whole
/// 16-float registers.
inline int paddedLanes(int vote_lanes) { return (vote_lanes + 15) / 16 * 16; }

enum class ShortVoteKernel { kNone, kNarrow, kShift };
inline ShortVoteKernel shortVoteKernel(int lanes, int vote_lanes) {
  if (lanes != 16 || 17 - vote_lanes < 4) return ShortVoteKernel::kNone;
  return vote_lanes >= 8 ? ShortVoteKernel::kShift : ShortVoteKernel::kNarrow;
}
/// Registers per tap (16 lanes each) of the kNarrow kernel's padded weights, 0 where it is not
/// used (no TileJob::wz is built).
inline int narrowRegisters(int lanes, int vote_lanes) {
  return shortVoteKernel(lanes, vote_lanes) == ShortVoteKernel::kNarrow ? 1 : 0;
}

/// Forward: accumulates every input cell's votes into the output columns.
using VoteTileFn = void (*)(const TileJob&);
void voteTileGeneric(const TileJob& job);
/// Backward: columns hold dLoss/dz; accumulates grad_wp and grad_in.
void backTileGeneric(const TileJob& job);

#if defined(VOTE3DEEP_HAVE_AVX512_KERNELS)
/// Built only when CMake compiles voting_kernels_avx512.cpp (x86-64 GCC/Clang).
void voteTileAvx512(const TileJob& job);
#endif

/// The fastest forward kernel this CPU runs (AVX-512 when supported and not disabled by the
/// environment variable VOTE3DEEP_DISABLE_SIMD=1).
VoteTileFn selectVoteTile();
/// Whether kernel fn reads TileJob's non-zero lists (nz_*: the AVX-512 short-vote kernels) --
/// otherwise it reads the dense features in_f.
bool readsNonzeroLists(VoteTileFn fn, int vote_lanes);
/// Name of the kernel selectVoteTile() picks ("avx512" or "generic").
const char* voteKernelName();
/// Test hook: force the generic kernel (true) or restore automatic selection (false).
void forceGenericKernel(bool force);

}  // namespace detail
}  // namespace pcl_vote3deep
