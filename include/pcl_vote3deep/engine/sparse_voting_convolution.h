// SparseVotingConvolution: one sparse 3D convolutional layer of Vote3Deep, computed by
// feature-centric voting (paper eqs. 1-2): every occupied input cell casts votes, weighted by
// the flipped kernel, into the output cells of its receptive field.  Biases are constrained to
// be <= 0 and are added only to non-empty output cells; an optional ReLU follows, after which
// cells whose whole feature vector is zero are dropped, so sparsity carries to the next layer.
#pragma once

#include <cstdint>
#include <vector>

#include "pcl_vote3deep/engine/sparse_feature_grid.h"

namespace pcl_vote3deep {

/// Odd kernel extent per axis: (2I+1) x (2J+1) x (2K+1).
struct KernelSize {
  int x = 3, y = 3, z = 3;
  int volume() const { return x * y * z; }
  bool operator==(const KernelSize& o) const { return x == o.x && y == o.y && z == o.z; }
};

/// Per-layer sparsity and work counters, filled by every forward pass.
struct LayerStats {
  std::size_t cells_in = 0;        ///< occupied input cells
  std::size_t cells_out = 0;       ///< occupied output cells after ReLU pruning
  std::size_t cells_voted = 0;     ///< output cells that received votes (before ReLU pruning)
  std::uint64_t multiply_adds = 0; ///< multiply-adds actually performed
  double fraction_nonzero = 0.0;   ///< non-zero entries / (cells_out * C_out)
  double seconds = 0.0;            ///< wall time of the forward pass
};

class SparseVotingConvolution {
 public:
  /// Weight layout: w[((dx * ky + dy) * kz + dz) * Cin * Cout + cin * Cout + cout], where the
  /// offset of tap (dx, dy, dz) is (dx - I, dy - J, dz - K).  The layer computes eq. 1:
  ///   z(p, o) = sum_{d, c} w(d, c, o) h(p + d, c) + b(o)   for every output cell p
  /// whose receptive field holds at least one occupied input cell.
  SparseVotingConvolution(int in_channels, int out_channels, KernelSize kernel, bool relu);

  int inChannels() const { return in_channels_; }
  int outChannels() const { return out_channels_; }
  const KernelSize& kernel() const { return kernel_; }
  bool relu() const { return relu_; }

  std::vector<float>& weights() { return weights_; }
  const std::vector<float>& weights() const { return weights_; }
  std::vector<float>& biases() { return biases_; }
  const std::vector<float>& biases() const { return biases_; }
  /// Projects biases onto the constraint b <= 0 (call after each optimiser step).
  void clampBiases();

  /// Forward pass.  out gets the input's cell size and yaw.  Deterministic for any thread count
  /// up to float rounding.  Throws std::invalid_argument if in.channels() != inChannels().
  void forward(const SparseFeatureGrid& in, SparseFeatureGrid& out, LayerStats* stats = nullptr) const;

 private:
  int in_channels_, out_channels_;
  KernelSize kernel_;
  bool relu_;
  std::vector<float> weights_;
  std::vector<float> biases_;
};

}  // namespace pcl_vote3deep
