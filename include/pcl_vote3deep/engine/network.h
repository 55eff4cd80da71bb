// Network: a class-specific Vote3Deep detector CNN -- a stack of SparseVotingConvolution layers
// built from a ModelDescription (the paper's Models A-E of Table I, paper_models.h, or a custom
// stack), with He
// initialisation, parameter access for an optimiser, forward passes on whole grids and crops,
// and backpropagation with the L1 activation penalty for training.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/model_description.h"
#include "pcl_vote3deep/engine/paper_models.h"
#include "pcl_vote3deep/engine/score_threshold.h"
#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

namespace pcl_vote3deep {

/// A view of one contiguous run of floats (a layer's weights or biases in a gradient buffer).
struct FloatSpan {
  float* data = nullptr;
  std::size_t count = 0;
  std::size_t size() const { return count; }
  float& operator[](std::size_t i) const { return data[i]; }
  float* begin() const { return data; }
  float* end() const { return data + count; }
};

/// Gradients of all parameters in ONE contiguous buffer laid out exactly like
/// Network::flatParameters() (per layer: weights, then biases) -- what an optimiser's momentum
/// and an all-reduce across processes work on.  weights(l) / biases(l) view a layer's part.
class NetworkGradients {
 public:
  NetworkGradients() = default;
  /// Sized for net, all zero.
  explicit NetworkGradients(const class Network& net) { reset(net); }
  /// Sizes for net and zeroes everything.
  void reset(const class Network& net);
  /// Zeroes the values, keeping the layout.
  void setZero();
  /// True once sized (reset() or a copy of a sized one).
  bool sized() const { return !layout_.empty(); }
  /// True if the layout is that of net.
  bool matches(const class Network& net) const;
  std::size_t numLayers() const { return layout_.size(); }
  /// All values, flatParameters() order.
  std::vector<float>& values() { return values_; }
  const std::vector<float>& values() const { return values_; }
  std::size_t size() const { return values_.size(); }
  /// Layer l's weight / bias gradients (SparseVotingConvolution weight layout).
  FloatSpan weights(std::size_t layer);
  FloatSpan biases(std::size_t layer);
  const FloatSpan weights(std::size_t layer) const;
  const FloatSpan biases(std::size_t layer) const;
  /// Adds o (same layout) -- sums per-example gradients of a batch.  An unsized *this takes
  /// o's layout.  Throws std::invalid_argument on a layout mismatch.
  void add(const NetworkGradients& o);
  void scale(float s);

 private:
  struct LayerSlots {
    std::size_t weight_offset = 0, weight_count = 0, bias_offset = 0, bias_count = 0;
  };
  std::vector<LayerSlots> layout_;
  std::vector<float> values_;
};

/// What Network::forwardTrain() keeps for backward().
struct NetworkCache {
  std::vector<LayerCache> layers;
  SparseFeatureGrid output;  ///< the score grid (last layer's output; empty after forwardTrainAt)
  // forwardTrainAt() only: the score layer's input and the scored cells
  SparseFeatureGrid score_input;
  std::vector<CellCoord> score_cells;
  bool at_cells = false;
};

/// A parameter block an optimiser updates: weights or biases of one layer.
struct ParameterBlock {
  float* data = nullptr;
  std::size_t size = 0;
  int layer = 0;
  bool is_bias = false;
};

class Network {
 public:
  using Ptr = std::shared_ptr<Network>;
  using ConstPtr = std::shared_ptr<const Network>;

  /// Builds the layers (weights zero, biases zero).  Throws std::invalid_argument if the
  /// description is invalid (see ModelDescription::validate()).
  explicit Network(const ModelDescription& description);

  const ModelDescription& description() const { return description_; }
  std::size_t numLayers() const { return layers_.size(); }
  SparseVotingConvolution& layer(std::size_t i) { return layers_.at(i); }
  const SparseVotingConvolution& layer(std::size_t i) const { return layers_.at(i); }
  int inputChannels() const { return description_.input_channels; }
  KernelSize receptiveField() const { return description_.receptiveField(); }

  /// He initialisation (He et al. 2015): weights ~ N(0, 2 / fan_in), fan_in = kernel volume *
  /// C_in, from std::mt19937(seed); biases 0.  Same seed -> same weights.
  void initializeHe(std::uint32_t seed);

  /// Total number of parameters (weights + biases).
  std::size_t parameterCount() const;
  /// Weights and biases of every layer, in layer order (weights, then biases, per layer).
  std::vector<ParameterBlock> parameters();
  /// All parameters flattened in the order of parameters() -- the model file's weight order.
  std::vector<float> flatParameters() const;
  /// Inverse of flatParameters(); throws std::invalid_argument on a size mismatch.
  void setFlatParameters(const std::vector<float>& values);
  /// Projects every bias onto b <= 0 (call after each optimiser step).
  void clampBiases();

  /// Forward pass on a grid of inputChannels() features; returns the score grid (1 channel,
  /// every voted cell).  stats, if given, receives one LayerStats per layer.  Thread-safe for
  /// concurrent calls (e.g. one per orientation).
  SparseFeatureGrid forward(const SparseFeatureGrid& in,
                            std::vector<LayerStats>* stats = nullptr) const;
  /// Forward pass that returns only the cells scoring > threshold, without building the final
  /// (large) score grid: the detector's path on full frames.
  /// `search`: the final layer's search (SparseVotingConvolution::forwardScores, ScoreSearch).
  std::vector<ScoredCell> forwardScores(const SparseFeatureGrid& in, float threshold,
                                        std::vector<LayerStats>* stats = nullptr,
                                        const ScoreSearch& search = ScoreSearch()) const;

  /// forwardScores() from layer 1 on, for a network whose first layer ran shared with others
  /// (SharedFirstLayer): `hidden` holds layer 0's output, this network's maps at `maps`.  The
  /// scores are bitwise those of forwardScores() on layer 0's input.  stats, if given, gets one
  /// entry per layer, entry 0 left empty (SharedFirstLayer::layerStats() fills it).  Throws
  /// std::logic_error for a one-layer network.
  std::vector<ScoredCell> forwardScoresAfterFirst(const SparseFeatureGrid& hidden, InputMaps maps,
                                                  float threshold,
                                                  std::vector<LayerStats>* stats = nullptr,
                                                  const ScoreSearch& search = ScoreSearch()) const;

  /// Forward pass for training: fills cache (returns cache.output).
  const SparseFeatureGrid& forwardTrain(const SparseFeatureGrid& in, NetworkCache& cache,
                                        std::vector<LayerStats>* stats = nullptr) const;
  /// Backpropagates grad_output (dLoss/dscore for every row of cache.output) and the L1 sparsity
  /// penalty lambda * sum|h| / cells on the activations of every hidden (ReLU) layer, normalised
  /// per layer by its number of voted cells (paper section IV-B).  ADDS to grads (reset() it
  /// first; it is sized on first use).  Returns the penalty's value (add it to the loss).
  float backward(const NetworkCache& cache, const std::vector<float>& grad_output,
                 NetworkGradients& grads, float l1_lambda = 0.0f) const;

  /// Training on crops: hidden layers as forwardTrain(), the score layer evaluated only at
  /// `cells` (typically the crop centre, whose receptive field is the crop) -- the cheap path for
  /// the paper's crop training.  Returns one score per cell (the bias for a cell without votes;
  /// voted, if given, says which had votes).
  std::vector<float> forwardTrainAt(const SparseFeatureGrid& in,
                                    const std::vector<CellCoord>& cells, NetworkCache& cache,
                                    std::vector<LayerStats>* stats = nullptr,
                                    std::vector<char>* voted = nullptr) const;
  /// Backward pass of forwardTrainAt(): grad_scores holds dLoss/dscore per cell (e.g. from
  /// hingeLoss()).  L1 penalty and accumulation into grads as backward().
  float backwardAt(const NetworkCache& cache, const std::vector<float>& grad_scores,
                   NetworkGradients& grads, float l1_lambda = 0.0f) const;

 private:
  /// forwardScores() from layer `first` on, that layer reading `maps` of `in` where given.
  std::vector<ScoredCell> scoresFrom(std::size_t first, const SparseFeatureGrid& in,
                                     const InputMaps* maps, float threshold,
                                     std::vector<LayerStats>* stats,
                                     const ScoreSearch& search) const;
  /// Backpropagates g (dLoss/d output of layer end - 1) through layers end - 1 .. 0 with the L1
  /// penalty on the ReLU layers; g is consumed.  Returns the penalty.
  float backpropagate(const NetworkCache& cache, std::size_t end, std::vector<float>& g,
                      NetworkGradients& grads, float l1_lambda) const;

  ModelDescription description_;
  std::vector<SparseVotingConvolution> layers_;
};

}  // namespace pcl_vote3deep
