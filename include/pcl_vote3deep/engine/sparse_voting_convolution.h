// SparseVotingConvolution: one sparse 3D convolutional layer of Vote3Deep, computed by
// feature-centric voting (paper eqs. 1-2): every occupied input cell casts votes, weighted by
// the flipped kernel, into the output cells of its receptive field.  Biases are constrained to
// be <= 0 and are added only to non-empty output cells; an optional ReLU follows, after which
// cells whose whole feature vector is zero are dropped, so sparsity carries to the next layer.
//
// Also the training side of the layer: forwardTrain() keeps a LayerCache, backward() returns the
// gradients with respect to weights, biases and inputs, l1Penalty() adds the paper's L1
// activation penalty (section IV-B).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/score_threshold.h"
#include "pcl_vote3deep/engine/sparse_feature_grid.h"

namespace pcl_vote3deep {

/// Odd kernel extent per axis: (2I+1) x (2J+1) x (2K+1).
struct KernelSize {
  int x = 3, y = 3, z = 3;
  int volume() const { return x * y * z; }
  bool operator==(const KernelSize& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const KernelSize& o) const { return !(*this == o); }
};

/// Per-layer sparsity and work counters, filled by every forward pass.
struct LayerStats {
  std::size_t cells_in = 0;     ///< occupied input cells (non-zero feature vectors)
  std::size_t cells_out = 0;    ///< occupied output cells after ReLU pruning
  std::size_t cells_voted = 0;  ///< output cells that received votes (before ReLU pruning)
  /// Voted cells actually computed: cells_voted, less those of the output columns that
  /// forwardScores() skipped because an exact bound keeps them at or below the threshold.
  std::size_t cells_scored = 0;
  std::uint64_t multiply_adds = 0;  ///< multiply-adds needed: cells_in * volume * Cin * Cout
  /// Multiply-adds with non-zero input features only (nonzero features * volume * Cout): what
  /// a channel-skipping kernel needs (the AVX-512 kernel skips zero channels for short votes,
  /// kz * Cout <= 13, e.g. 1-map score layers; the others vote whole feature vectors).
  std::uint64_t multiply_adds_nonzero = 0;
  double fraction_nonzero = 0.0;  ///< non-zero entries / (cells_out * C_out)
  double seconds = 0.0;           ///< wall time of the forward pass
};

/// How forwardScores() searches the score layer's output.  stride 1 (the default): every voted
/// cell, exact.  stride s > 1: coarse to fine -- first only the output columns of every s-th x
/// (x = 0 mod s, along the kernel's long axis; the votes skip the other rows of a tile whole),
/// whose cells above threshold - margin become candidates, then the other columns within s - 1
/// (in x and y) of a candidate's column.  The scores returned are bitwise those of the full
/// search (each computed cell is summed exactly as there); a cell above the threshold is missed
/// only where every lattice column next to it stays at or below threshold - margin or holds no
/// voted cell.  A detection's score is a broad peak over its object (a car's spans its 23-cell
/// kernel), so the lattice finds the peaks at about 1/s of the votes.
struct ScoreSearch {
  int stride = 1;
  float margin = 0.0f;
  /// The lattice's stride in y as well (1: every y): its columns are those of x = 0 (mod stride)
  /// and y = 0 (mod stride_y); the second pass covers max(stride, stride_y) - 1 around a
  /// candidate.  The votes into it stay one run of taps per input column (the taps of one
  /// residue packed together).
  int stride_y = 1;
};

/// Which maps of a wider input grid a layer reads: maps [first, first + inChannels()) of every
/// row (one network's maps in the output of a SharedFirstLayer).  Rows whose maps there are all
/// zero cast no votes, as all-zero rows of a grid of the layer's own width.
struct InputMaps {
  int first = 0;
};

/// Why `search` is no valid ScoreSearch (a stride outside [1, 64], a margin negative or not
/// finite), or "" where it is one.
std::string scoreSearchProblem(const ScoreSearch& search);

/// The ScoreSearch written "STRIDE,MARGIN[,STRIDE_Y]" (whole strides; the command-line and
/// model-edit spelling).  Throws std::invalid_argument saying what is wrong.
ScoreSearch parseScoreSearch(const std::string& text);

/// What forwardTrain() keeps for backward(): the active input cells (sorted by column), the
/// pre-activations of every voted output cell and the map from output rows to voted cells.
/// Opaque apart from the counters; valid for the layer object and weights it was made with.
struct LayerCache {
  std::size_t cells_in = 0;     ///< active input cells
  std::size_t cells_voted = 0;  ///< voted output cells (the L1 penalty's normaliser)
  std::size_t cells_out = 0;    ///< rows of the output grid
  int in_rows_total = 0;        ///< rows of the input grid (grad_in is sized to it)
  // ---- internal ----
  std::vector<CellCoord> in_coords;     ///< active input cells, column-sorted
  std::vector<float> in_features;       ///< their features, cells_in x Cin
  std::vector<std::int32_t> in_rows;    ///< their rows in the input grid
  std::vector<float> pre_activation;    ///< z of every voted cell, cells_voted x Cout
  std::vector<std::int32_t> voted_out;  ///< output row of every voted cell, -1 if pruned
};

class SparseVotingConvolution {
 public:
  using Ptr = std::shared_ptr<SparseVotingConvolution>;
  using ConstPtr = std::shared_ptr<const SparseVotingConvolution>;

  /// Weight layout: w[((dx * ky + dy) * kz + dz) * Cin * Cout + cin * Cout + cout], where the
  /// offset of tap (dx, dy, dz) is (dx - I, dy - J, dz - K).  The layer computes eq. 1:
  ///   z(p, o) = sum_{d, c} w(d, c, o) h(p + d, c) + b(o)   for every output cell p
  /// whose receptive field holds at least one occupied input cell.
  /// Throws std::invalid_argument for non-positive channel counts or even/non-positive kernels.
  SparseVotingConvolution(int in_channels, int out_channels, KernelSize kernel, bool relu);

  int inChannels() const { return in_channels_; }
  int outChannels() const { return out_channels_; }
  const KernelSize& kernel() const { return kernel_; }
  bool relu() const { return relu_; }
  std::size_t weightCount() const { return weights_.size(); }
  /// True if the layer's votes are short (kz * Cout <= 13 lanes, e.g. a 1-map score layer): the
  /// AVX-512 kernel then sums them through the non-zero input features, grouped otherwise than
  /// the long votes of a wider layer of the same kernel (SharedFirstLayer needs long ones).
  bool shortVotes() const;

  std::vector<float>& weights() { return weights_; }
  const std::vector<float>& weights() const { return weights_; }
  std::vector<float>& biases() { return biases_; }
  const std::vector<float>& biases() const { return biases_; }
  /// Projects biases onto the constraint b <= 0 (call after each optimiser step).
  void clampBiases();

  /// Forward pass.  out gets the input's cell size and yaw.  Output rows are ordered by tile,
  /// column (x, y) and z, independent of the input's row order and of the thread count; values
  /// are bitwise identical for any thread count.  Input cells whose feature vector is all zero
  /// cast no votes.  Throws std::invalid_argument if in.channels() != inChannels().
  void forward(const SparseFeatureGrid& in, SparseFeatureGrid& out,
               LayerStats* stats = nullptr) const;
  /// forward() reading only the maps `maps` of a wider grid: the same output, bitwise, as
  /// forward() on a grid of those maps alone.  Throws std::invalid_argument if they do not lie
  /// within in.channels().
  void forward(const SparseFeatureGrid& in, InputMaps maps, SparseFeatureGrid& out,
               LayerStats* stats = nullptr) const;

  /// Forward pass that also fills cache for backward().
  void forwardTrain(const SparseFeatureGrid& in, SparseFeatureGrid& out, LayerCache& cache,
                    LayerStats* stats = nullptr) const;

  /// Forward pass fused with thresholding: returns the voted output cells whose feature in
  /// `channel` (after bias and the optional ReLU) exceeds threshold, without building the output
  /// grid (the final score layer's output is millions of cells on a full frame).  Sorted like
  /// forward()'s rows.  Output columns that an exact upper bound keeps at or below the threshold
  /// are not computed (see setScoreBound(); stats->cells_scored counts the cells computed);
  /// `search` a coarse-to-fine search (ScoreSearch).  Throws std::invalid_argument for a
  /// channel out of range, a stride outside [1, 64] or a negative or non-finite margin.
  std::vector<ScoredCell> forwardScores(const SparseFeatureGrid& in, float threshold,
                                        int channel = 0, LayerStats* stats = nullptr,
                                        const ScoreSearch& search = ScoreSearch()) const;
  /// forwardScores() reading only the maps `maps` of a wider grid (as forward(in, maps, ...)).
  std::vector<ScoredCell> forwardScores(const SparseFeatureGrid& in, InputMaps maps,
                                        float threshold, int channel = 0,
                                        LayerStats* stats = nullptr,
                                        const ScoreSearch& search = ScoreSearch()) const;

  /// Backward pass for the forwardTrain() that produced cache.  grad_out holds dLoss/dh for the
  /// output grid, row-major cells_out x Cout.  Writes (overwrites) grad_in (in_rows_total x Cin,
  /// zero for input rows that cast no votes), and ADDS to grad_w (weightCount()) and grad_b
  /// (Cout), which must be sized (they are resized and zeroed if empty).  Pass nullptr for
  /// grad_in to skip the input gradient (first layer).  Single-threaded and deterministic:
  /// trainers parallelise over the examples of a batch.
  void backward(const LayerCache& cache, const std::vector<float>& grad_out,
                std::vector<float>* grad_in, std::vector<float>& grad_w,
                std::vector<float>& grad_b) const;

  /// Evaluates the layer only at the given output cells (eq. 1, bias and the optional ReLU):
  /// returns cells.size() x Cout values.  voted (optional) receives 1 for cells whose receptive
  /// field holds an occupied input cell, 0 otherwise (such cells are not in forward()'s output;
  /// their value is the bias).  Cost ~ cells.size() * min(volume, in.size()) * Cin * Cout: the
  /// way to score the centre of a training crop without the whole dilated score grid.
  std::vector<float> forwardAt(const SparseFeatureGrid& in, const std::vector<CellCoord>& cells,
                               std::vector<char>* voted = nullptr) const;
  /// Backward pass of forwardAt() on the same in and cells: grad_out is cells.size() x Cout
  /// (dLoss/dvalue).  Writes grad_in (in.size() x Cin; all-zero rows get 0) if given, ADDS to
  /// grad_w and grad_b (sized and zeroed if empty).  Unvoted cells contribute to grad_b only.
  void backwardAt(const SparseFeatureGrid& in, const std::vector<CellCoord>& cells,
                  const std::vector<float>& grad_out, std::vector<float>* grad_in,
                  std::vector<float>& grad_w, std::vector<float>& grad_b) const;

  /// The paper's L1 sparsity penalty on this layer's activations h (the output grid of the
  /// forwardTrain() that made cache): lambda * sum |h| / cells_voted, normalised by the number
  /// of spatial cells of the layer's output map (the voted cells, i.e. the dilated support).
  /// Returns the penalty and adds its gradient to grad_out (cells_out x Cout; resized and zeroed
  /// if empty).  Cells that are absent from the map have h = 0 and contribute nothing.
  float l1Penalty(const LayerCache& cache, float lambda, std::vector<float>& grad_out) const;

  /// Name of the voting kernel forward() uses on this CPU: "avx512" (run-time detected; set the
  /// environment variable VOTE3DEEP_DISABLE_SIMD=1 to turn it off) or "generic".
  static const char* kernelName();
  /// Forces the portable kernel (tests compare both; benchmarks report both).
  static void forceGenericKernel(bool force);
  /// forwardScores() skips the output columns whose cells provably cannot exceed the threshold
  /// (an upper bound from the kernel's per-block maxima, float rounding included: the returned
  /// scores are bitwise those without it).  Off by default: on the bundled models the bound
  /// costs more than the voting it saves (docs/results.md, "Score bound"); on with the
  /// environment variable VOTE3DEEP_SCORE_BOUND=1 or setScoreBound(true).
  static void setScoreBound(bool enabled);
  static bool scoreBound();

 private:
  struct Impl;
  void run(const SparseFeatureGrid& in, SparseFeatureGrid* out, LayerCache* cache,
           std::vector<ScoredCell>* scores, float threshold, int channel, LayerStats* stats,
           const ScoreSearch& search = ScoreSearch(), const InputMaps* maps = nullptr) const;

  int in_channels_, out_channels_;
  KernelSize kernel_;
  bool relu_;
  std::vector<float> weights_;
  std::vector<float> biases_;
};

}  // namespace pcl_vote3deep
