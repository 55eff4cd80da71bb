// Internal: an exact upper bound on a score layer's output per output column of a tile, so that
// SparseVotingConvolution::forwardScores() votes only into the columns that can hold a cell above
// the threshold.  Raw pointers only (it works on the voting kernels' TileJob).
//
// For an output cell p the layer computes z(p) = b + sum_{d, c} w(d, c) h(p + d, c).  Splitting
// the kernel's x extent into blocks (dx ranges), every occupied input cell q in p's receptive
// field meets exactly one tap d, in one block B and at one z offset dz, so
//   w(d, c) h(q, c) <= M(B, dz, c) h(q, c)   with M = max over the block's (dx, dy) taps at dz
// (min for h < 0).  Per input column of the tile's window the values are convolved along z and
// the largest z-window sum kept (per block); an output column's bound is the sum of those over
// its kx x ky window columns, an upper bound of every cell of the column.  Values are rounded up
// to integers of a fixed unit, so the sums are exact.  The float rounding of the kernels' own sum
// (any order, with or without FMA) is covered by adding gamma * sum_c max|w(., c)| |h(q, c)| per
// cell and gamma * |b|, gamma = 1.01 (N + 2) 2^-24, N = volume * Cin terms: a column is skipped
// only when no float result the kernels can produce there exceeds the threshold, so the scores
// that are returned are bitwise those of the unpruned layer.
#pragma once

#include <cstdint>
#include <vector>

#include "voting_kernels.h"

namespace pcl_vote3deep {
namespace detail {

class ScoreBound {
 public:
  /// Per-thread buffers of pruneTile().
  struct Scratch {
    std::vector<std::int32_t> b;  // per non-empty window column and block: z-convolution
    std::vector<std::int32_t> y;  // per window column and block: its largest value
    std::vector<double> cell;
  };

  /// weights in SparseVotingConvolution's layout w[((dx * ky + dy) * kz + dz) * cin * cout +
  /// c * cout + o]; the bound is for output channel `channel` (bias `bias`) after `relu`.
  /// x_blocks: number of dx ranges with their own maxima (clamped to [1, kx]).
  ScoreBound(const float* weights, float bias, int kx, int ky, int kz, int cin, int cout,
             int channel, int x_blocks);

  /// Sets the integer unit from the largest |feature| per channel of the input (cin values):
  /// no sum over a receptive field can overflow 32 bits.
  void setScale(const float* max_abs_feature);

  /// Sets columns[c] (the tile's tile_x * tile_y output columns, job.columns) to nullptr for the
  /// tile's output columns whose every voted cell has an upper bound <= threshold (omask: the
  /// tile's voted z bits, `words` 64-bit words per column; zt: the tile's z extent).  Returns the
  /// voted cells left in live columns.
  std::size_t pruneTile(const TileJob& job, float** columns, const std::uint64_t* omask, int words,
                        int zt, float threshold, bool use_nonzero_lists, Scratch& s) const;

 private:
  int kx_, ky_, kz_, cin_, nb_;
  std::vector<int> block_lo_, block_hi_;  // dx range [lo, hi] of each block
  std::vector<double> mmax_, mmin_;       // [(b * kz + dz) * cin + c]
  std::vector<double> mabs_;              // [c], over the whole kernel
  double gamma_ = 0.0, bias_ = 0.0, unit_ = 1.0;
};

}  // namespace detail
}  // namespace pcl_vote3deep
