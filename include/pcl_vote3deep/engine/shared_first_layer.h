// SharedFirstLayer: the first layers of several networks that read the same feature grid, run
// as one layer whose output maps are theirs side by side.  A pass of a layer costs mostly per
// cell (sorting the input, building tiles, emitting the voted cells), not per map, so the three
// classes' 3x3x3 first layers on one orientation's grid cost about what one of them does.
// Every value is the one the network's own first layer computes (bitwise: each output map is
// summed in the same order whatever the layer's width), and the next layer reads the network's
// maps in place (InputMaps).
#pragma once

#include <cstddef>
#include <vector>

#include "pcl_vote3deep/engine/network.h"
#include "pcl_vote3deep/engine/sparse_feature_grid.h"
#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

namespace pcl_vote3deep {

class SharedFirstLayer {
 public:
  /// True if a and b can share their first layer: both have two layers or more and their first
  /// layers the same kernel, input channels and ReLU (weights and map counts may differ) and
  /// long votes (SparseVotingConvolution::shortVotes() false: kz * maps > 13, e.g. 3x3x3 with
  /// 8 maps), summed in the same order as in the wider shared layer.
  static bool compatible(const Network& a, const Network& b);

  /// The first layers of `networks` (kept by pointer: they must outlive this object), their
  /// maps in this order.  Throws std::invalid_argument for an empty list, a null network or two
  /// that are not compatible().
  explicit SharedFirstLayer(const std::vector<const Network*>& networks);

  std::size_t size() const { return networks_.size(); }
  const Network& network(std::size_t i) const { return *networks_.at(i); }
  /// Where network i's maps lie in the output (Network::forwardScoresAfterFirst()).
  InputMaps maps(std::size_t i) const { return InputMaps{first_.at(i)}; }
  /// The layer the networks share (output maps: every network's, in order).
  const SparseVotingConvolution& layer() const { return layer_; }

  /// Runs the shared layer on `in` (the networks' common input): out holds every network's
  /// first-layer maps; a cell is kept where any of them is non-zero.
  void forward(const SparseFeatureGrid& in, SparseFeatureGrid& out,
               LayerStats* stats = nullptr) const;

  /// Network i's first-layer statistics as its own first layer would report them, from the
  /// shared pass's (`shared`) and those of network i's second layer on the shared output
  /// (`second`: its active input cells are the cells where network i's maps are non-zero).
  /// The seconds are the shared pass's, split by the networks' map counts.
  LayerStats layerStats(std::size_t i, const LayerStats& shared, const LayerStats& second) const;

 private:
  std::vector<const Network*> networks_;
  std::vector<int> first_;
  SparseVotingConvolution layer_;
};

}  // namespace pcl_vote3deep
