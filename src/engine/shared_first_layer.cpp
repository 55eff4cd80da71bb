#include "pcl_vote3deep/engine/shared_first_layer.h"

#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

namespace {

/// The shared layer's shape, its weights still zero: the networks' common first-layer shape with
/// all their maps.  Validates the list once.
SparseVotingConvolution sharedShape(const std::vector<const Network*>& networks) {
  if (networks.empty())
    throw std::invalid_argument("SharedFirstLayer: no network to share a first layer");
  int maps = 0;
  for (std::size_t i = 0; i < networks.size(); ++i) {
    if (!networks[i])
      throw std::invalid_argument("SharedFirstLayer: network " + std::to_string(i) + " is null");
    if (!SharedFirstLayer::compatible(*networks[0], *networks[i]))
      throw std::invalid_argument(
          "SharedFirstLayer: network " + std::to_string(i) +
          " cannot share the first layer of network 0 (both need two layers or more and first "
          "layers of the same kernel, input channels and ReLU, with votes of more than 13 lanes)");
    maps += networks[i]->layer(0).outChannels();
  }
  const SparseVotingConvolution& first = networks[0]->layer(0);
  return SparseVotingConvolution(first.inChannels(), maps, first.kernel(), first.relu());
}

}  // namespace

bool SharedFirstLayer::compatible(const Network& a, const Network& b) {
  if (a.numLayers() < 2 || b.numLayers() < 2) return false;
  const SparseVotingConvolution &la = a.layer(0), &lb = b.layer(0);
  // Short votes are summed in another order than the shared layer's long ones.
  return la.kernel() == lb.kernel() && la.inChannels() == lb.inChannels() &&
         la.relu() == lb.relu() && !la.shortVotes() && !lb.shortVotes();
}

SharedFirstLayer::SharedFirstLayer(const std::vector<const Network*>& networks)
    : networks_(networks), layer_(sharedShape(networks)) {
  // Weight layout (SparseVotingConvolution): w[(tap * Cin + c) * Cout + o]; network k's maps
  // are the output maps [first_k, first_k + Cout_k).
  const int cin = layer_.inChannels(), cout = layer_.outChannels();
  const int taps = layer_.kernel().volume();
  int first = 0;
  for (const Network* net : networks_) {
    const SparseVotingConvolution& l = net->layer(0);
    const int n = l.outChannels();
    for (int t = 0; t < taps; ++t)
      for (int c = 0; c < cin; ++c)
        for (int o = 0; o < n; ++o)
          layer_.weights()[(static_cast<std::size_t>(t) * cin + c) * cout + first + o] =
              l.weights()[(static_cast<std::size_t>(t) * cin + c) * n + o];
    for (int o = 0; o < n; ++o)
      layer_.biases()[static_cast<std::size_t>(first + o)] = l.biases()[o];
    first_.push_back(first);
    first += n;
  }
}

void SharedFirstLayer::forward(const SparseFeatureGrid& in, SparseFeatureGrid& out,
                               LayerStats* stats) const {
  layer_.forward(in, out, stats);
}

LayerStats SharedFirstLayer::layerStats(std::size_t i, const LayerStats& shared,
                                        const LayerStats& second) const {
  const SparseVotingConvolution& own = networks_.at(i)->layer(0);
  const SparseVotingConvolution& next = networks_[i]->layer(1);
  const auto maps = static_cast<std::uint64_t>(own.outChannels());
  const auto all = static_cast<std::uint64_t>(layer_.outChannels());
  LayerStats s;
  s.cells_in = shared.cells_in;
  s.cells_voted = shared.cells_voted;
  s.cells_scored = shared.cells_scored;
  s.cells_out = second.cells_in;  // the cells where this network's maps are non-zero
  s.multiply_adds = shared.multiply_adds / all * maps;
  s.multiply_adds_nonzero = shared.multiply_adds_nonzero / all * maps;
  // The second layer counts its non-zero input features: multiply_adds_nonzero = nonzero *
  // volume * Cout.
  const std::uint64_t nonzero =
      second.multiply_adds_nonzero / (static_cast<std::uint64_t>(next.kernel().volume()) *
                                      static_cast<std::uint64_t>(next.outChannels()));
  s.fraction_nonzero = s.cells_out ? static_cast<double>(nonzero) /
                                         (static_cast<double>(s.cells_out) * own.outChannels())
                                   : 0.0;
  s.seconds = shared.seconds * static_cast<double>(maps) / static_cast<double>(all);
  return s;
}

}  // namespace pcl_vote3deep
