// Network: a class-specific Vote3Deep detector CNN -- a stack of SparseVotingConvolution layers
// built from a ModelDescription (the paper's Models A-E of Table I or a custom stack), with He
// initialisation, parameter access for an optimiser, forward passes on whole grids and crops,
// and backpropagation with the L1 activation penalty for training.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/score_threshold.h"
#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

namespace pcl_vote3deep {

/// One layer of a model: kernel, output feature maps, ReLU or linear.
struct LayerDescription {
  KernelSize kernel;
  int out_channels = 8;
  bool relu = true;
  bool operator==(const LayerDescription& o) const {
    return kernel == o.kernel && out_channels == o.out_channels && relu == o.relu;
  }
};

/// Architecture of a network: input channels and the layer stack (last layer = score layer).
struct ModelDescription {
  std::string name;        ///< "A".."E" for the paper's models, free text otherwise
  int input_channels = 6;  ///< the paper's 6 features: occupancy, mean/var reflectance, 3 shape
  std::vector<LayerDescription> layers;

  /// Total receptive field: 1 + sum(k_i - 1) per axis.
  KernelSize receptiveField() const;
  /// Throws std::invalid_argument naming the problem: no layers, non-positive or even kernel
  /// sizes, non-positive channel counts, a ReLU on the last layer, more than one output channel.
  void validate() const;
  bool operator==(const ModelDescription& o) const {
    return name == o.name && input_channels == o.input_channels && layers == o.layers;
  }
};

/// Fixed bounding box of a class in metres: length along x, width along y, height along z of
/// the (rotated) grid frame.
struct ObjectBox {
  float length = 0.0f, width = 0.0f, height = 0.0f;
};

/// Default fixed boxes, KITTI-typical sizes near the 95th percentile of the training labels:
/// Car 4.5 x 1.9 x 1.7, Pedestrian 1.0 x 0.9 x 1.9, Cyclist 1.9 x 0.9 x 1.9 (l x w x h, m).
/// Placeholders: the training stage replaces them with the 95th percentile of its own ground
/// truth (paper section III).  Case-insensitive; throws std::invalid_argument for other names.
ObjectBox defaultClassBox(const std::string& class_name);

/// Receptive field (cells per axis) for a class box: per axis the smallest odd cell count
/// >= size / cell_size + margin_cells, i.e. the box plus at least margin_cells of context (one
/// cell by default, covering the discretisation offset), rounded up to odd so the detection cell
/// is the centre.  Car at 0.2 m: 22.5+1 -> 25, 9.5+1 -> 11, 8.5+1 -> 11.
KernelSize receptiveFieldForBox(const ObjectBox& box, float cell_size = 0.2f,
                                float margin_cells = 1.0f);

/// The paper's Table I models: A: RF; B: 3^3, RF; C: 5^3, RF; D: 3^3, 3^3, RF; E: 5^3, 3^3, RF.
/// Hidden layers have hidden_filters maps and ReLU; the final layer is linear with one output
/// and kernel total_rf - sum(k_i - 1), so the network's total receptive field is total_rf.
/// Throws std::invalid_argument for an unknown model letter or a receptive field too small.
ModelDescription paperModel(char model, const KernelSize& total_rf, int hidden_filters = 8,
                            int input_channels = 6);
/// paperModel() with the receptive field from receptiveFieldForBox(box, cell_size).
ModelDescription paperModel(char model, const ObjectBox& box, float cell_size = 0.2f,
                            int hidden_filters = 8, int input_channels = 6);

/// Gradients of all parameters, shaped like the network's layers.
struct NetworkGradients {
  std::vector<std::vector<float>> weights, biases;
  /// Sizes for net and zeroes everything.
  void reset(const class Network& net);
  /// Adds o (same shape) -- sums per-example gradients of a batch.
  void add(const NetworkGradients& o);
  void scale(float s);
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
  std::vector<ScoredCell> forwardScores(const SparseFeatureGrid& in, float threshold,
                                        std::vector<LayerStats>* stats = nullptr) const;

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
  /// Backpropagates g (dLoss/d output of layer end - 1) through layers end - 1 .. 0 with the L1
  /// penalty on the ReLU layers; g is consumed.  Returns the penalty.
  float backpropagate(const NetworkCache& cache, std::size_t end, std::vector<float>& g,
                      NetworkGradients& grads, float l1_lambda) const;

  ModelDescription description_;
  std::vector<SparseVotingConvolution> layers_;
};

}  // namespace pcl_vote3deep
