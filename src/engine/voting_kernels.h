// Internal: the voting inner loops of SparseVotingConvolution, over one output tile.  Raw
// pointers only (no Eigen, no PCL), so that an AVX-512 copy can be compiled in its own
// translation unit and chosen at run time (the default build stays baseline x86-64).
#pragma once

#include <cstdint>

namespace pcl_vote3deep {
namespace detail {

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
  const std::int32_t* col_start = nullptr;
  const std::int32_t* col_count = nullptr;
  const std::int32_t* in_z = nullptr;  ///< z of each sorted input cell
  const float* in_f = nullptr;         ///< features of each sorted input cell (cin each)
  /// The non-zero features of each sorted input cell, compacted: in_nnz[r] of them, values
  /// in_nzv[r * cin + k] of channels in_nzc[r * cin + k], k < in_nnz[r] (increasing channels).
  const std::int32_t* in_nnz = nullptr;
  const float* in_nzv = nullptr;
  const std::int32_t* in_nzc = nullptr;
  int zlo = 0;  ///< min input z of the window: a cell at z votes from column index (z - zlo) * cout
  int kz = 1;
  /// Packed weights: wp[((dx * ky + dy) * cin + c) * lanes + m * cout + o] = w(dx, dy, kz-1-m, c,
  /// o)
  const float* wp = nullptr;
  /// lanes == 16 only (else null): the packed weights zero-padded in front,
  /// wz[(tap * cin + c) * 32 + 16 + l] = wp[(tap * cin + c) * 16 + l], wz[(tap * cin + c) * 32 + l]
  /// = 0 for l < 16, so that an unaligned 16-lane load at 16 - s is the tap's vote vector of
  /// channel c shifted up by s lanes (tap = dx * ky + dy).
  const float* wz = nullptr;
  float* const* columns = nullptr;  ///< tile_x * tile_y output column pointers
  float* grad_wp = nullptr;         ///< backward only: same layout as wp
  float* grad_in = nullptr;         ///< backward only: per sorted input cell, cin each
};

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
/// Name of the kernel selectVoteTile() picks ("avx512" or "generic").
const char* voteKernelName();
/// Test hook: force the generic kernel (true) or restore automatic selection (false).
void forceGenericKernel(bool force);

}  // namespace detail
}  // namespace pcl_vote3deep
