#include "pcl_vote3deep/engine/network.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

namespace {
// Per-thread scratch the layers' backward passes add into (they take std::vector); its sum is
// then added to the contiguous gradient buffer.  One layer at a time, so one pair suffices.
std::vector<float>& scratchWeights(std::size_t n) {
  thread_local std::vector<float> w;
  w.assign(n, 0.0f);
  return w;
}
std::vector<float>& scratchBiases(std::size_t n) {
  thread_local std::vector<float> b;
  b.assign(n, 0.0f);
  return b;
}
void accumulate(const std::vector<float>& from, FloatSpan to) {
  for (std::size_t k = 0; k < to.size(); ++k) to[k] += from[k];
}
}  // namespace

void NetworkGradients::reset(const Network& net) {
  layout_.assign(net.numLayers(), LayerSlots());
  std::size_t k = 0;
  for (std::size_t i = 0; i < net.numLayers(); ++i) {
    LayerSlots& s = layout_[i];
    s.weight_offset = k;
    s.weight_count = net.layer(i).weights().size();
    k += s.weight_count;
    s.bias_offset = k;
    s.bias_count = net.layer(i).biases().size();
    k += s.bias_count;
  }
  values_.assign(k, 0.0f);
}

void NetworkGradients::setZero() { std::fill(values_.begin(), values_.end(), 0.0f); }

bool NetworkGradients::matches(const Network& net) const {
  if (layout_.size() != net.numLayers() || values_.size() != net.parameterCount()) return false;
  for (std::size_t i = 0; i < layout_.size(); ++i)
    if (layout_[i].weight_count != net.layer(i).weights().size() ||
        layout_[i].bias_count != net.layer(i).biases().size())
      return false;
  return true;
}

FloatSpan NetworkGradients::weights(std::size_t layer) {
  const LayerSlots& s = layout_.at(layer);
  return FloatSpan{values_.data() + s.weight_offset, s.weight_count};
}
FloatSpan NetworkGradients::biases(std::size_t layer) {
  const LayerSlots& s = layout_.at(layer);
  return FloatSpan{values_.data() + s.bias_offset, s.bias_count};
}
const FloatSpan NetworkGradients::weights(std::size_t layer) const {
  return const_cast<NetworkGradients*>(this)->weights(layer);
}
const FloatSpan NetworkGradients::biases(std::size_t layer) const {
  return const_cast<NetworkGradients*>(this)->biases(layer);
}

void NetworkGradients::add(const NetworkGradients& o) {
  if (!sized()) {
    *this = o;
    return;
  }
  bool same = o.layout_.size() == layout_.size() && o.values_.size() == values_.size();
  for (std::size_t i = 0; same && i < layout_.size(); ++i)
    same = o.layout_[i].weight_count == layout_[i].weight_count &&
           o.layout_[i].bias_count == layout_[i].bias_count;
  if (!same) throw std::invalid_argument("NetworkGradients::add: layout mismatch");
  for (std::size_t k = 0; k < values_.size(); ++k) values_[k] += o.values_[k];
}

void NetworkGradients::scale(float s) {
  for (float& x : values_) x *= s;
}

Network::Network(const ModelDescription& description) : description_(description) {
  description_.validate();
  int cin = description_.input_channels;
  layers_.reserve(description_.layers.size());
  for (const LayerDescription& l : description_.layers) {
    layers_.emplace_back(cin, l.out_channels, l.kernel, l.relu);
    cin = l.out_channels;
  }
}

void Network::initializeHe(std::uint32_t seed) {
  std::mt19937 rng(seed);
  for (SparseVotingConvolution& l : layers_) {
    const double fan_in = static_cast<double>(l.kernel().volume()) * l.inChannels();
    std::normal_distribution<float> n(0.0f, static_cast<float>(std::sqrt(2.0 / fan_in)));
    for (float& w : l.weights()) w = n(rng);
    std::fill(l.biases().begin(), l.biases().end(), 0.0f);
  }
}

std::size_t Network::parameterCount() const {
  std::size_t n = 0;
  for (const auto& l : layers_) n += l.weights().size() + l.biases().size();
  return n;
}

std::vector<ParameterBlock> Network::parameters() {
  std::vector<ParameterBlock> p;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    p.push_back(ParameterBlock{layers_[i].weights().data(), layers_[i].weights().size(),
                               static_cast<int>(i), false});
    p.push_back(ParameterBlock{layers_[i].biases().data(), layers_[i].biases().size(),
                               static_cast<int>(i), true});
  }
  return p;
}

std::vector<float> Network::flatParameters() const {
  std::vector<float> v;
  v.reserve(parameterCount());
  for (const auto& l : layers_) {
    v.insert(v.end(), l.weights().begin(), l.weights().end());
    v.insert(v.end(), l.biases().begin(), l.biases().end());
  }
  return v;
}

void Network::setFlatParameters(const std::vector<float>& values) {
  if (values.size() != parameterCount())
    throw std::invalid_argument("Network::setFlatParameters: got " + std::to_string(values.size()) +
                                " values, the network has " + std::to_string(parameterCount()));
  std::size_t k = 0;
  for (auto& l : layers_) {
    std::copy(values.begin() + k, values.begin() + k + l.weights().size(), l.weights().begin());
    k += l.weights().size();
    std::copy(values.begin() + k, values.begin() + k + l.biases().size(), l.biases().begin());
    k += l.biases().size();
  }
}

void Network::clampBiases() {
  for (auto& l : layers_) l.clampBiases();
}

SparseFeatureGrid Network::forward(const SparseFeatureGrid& in,
                                   std::vector<LayerStats>* stats) const {
  if (stats) stats->assign(layers_.size(), LayerStats());
  SparseFeatureGrid a, b;
  const SparseFeatureGrid* cur = &in;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    SparseFeatureGrid& dst = (i % 2 == 0) ? a : b;
    layers_[i].forward(*cur, dst, stats ? &(*stats)[i] : nullptr);
    cur = &dst;
  }
  return std::move(layers_.size() % 2 == 1 ? a : b);
}

std::vector<ScoredCell> Network::scoresFrom(std::size_t first, const SparseFeatureGrid& in,
                                            const InputMaps* maps, float threshold,
                                            std::vector<LayerStats>* stats,
                                            const ScoreSearch& search) const {
  if (stats) stats->assign(layers_.size(), LayerStats());
  const auto st = [&](std::size_t i) { return stats ? &(*stats)[i] : nullptr; };
  SparseFeatureGrid a, b;
  const SparseFeatureGrid* cur = &in;
  for (std::size_t i = first; i + 1 < layers_.size(); ++i) {
    SparseFeatureGrid& dst = cur == &a ? b : a;
    if (i == first && maps)
      layers_[i].forward(*cur, *maps, dst, st(i));
    else
      layers_[i].forward(*cur, dst, st(i));
    cur = &dst;
  }
  const std::size_t last = layers_.size() - 1;
  if (last == first && maps)
    return layers_[last].forwardScores(*cur, *maps, threshold, 0, st(last), search);
  return layers_[last].forwardScores(*cur, threshold, 0, st(last), search);
}

std::vector<ScoredCell> Network::forwardScores(const SparseFeatureGrid& in, float threshold,
                                               std::vector<LayerStats>* stats,
                                               const ScoreSearch& search) const {
  return scoresFrom(0, in, nullptr, threshold, stats, search);
}

std::vector<ScoredCell> Network::forwardScoresAfterFirst(const SparseFeatureGrid& hidden,
                                                         InputMaps maps, float threshold,
                                                         std::vector<LayerStats>* stats,
                                                         const ScoreSearch& search) const {
  if (layers_.size() < 2)
    throw std::logic_error("Network::forwardScoresAfterFirst: the network has one layer");
  return scoresFrom(1, hidden, &maps, threshold, stats, search);
}

const SparseFeatureGrid& Network::forwardTrain(const SparseFeatureGrid& in, NetworkCache& cache,
                                               std::vector<LayerStats>* stats) const {
  if (stats) stats->assign(layers_.size(), LayerStats());
  cache.layers.resize(layers_.size());
  cache.at_cells = false;
  cache.score_cells.clear();
  cache.score_input = SparseFeatureGrid();
  SparseFeatureGrid a, b;
  const SparseFeatureGrid* cur = &in;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    SparseFeatureGrid& dst = (i + 1 == layers_.size()) ? cache.output : ((i % 2 == 0) ? a : b);
    layers_[i].forwardTrain(*cur, dst, cache.layers[i], stats ? &(*stats)[i] : nullptr);
    cur = &dst;
  }
  return cache.output;
}

std::vector<float> Network::forwardTrainAt(const SparseFeatureGrid& in,
                                           const std::vector<CellCoord>& cells, NetworkCache& cache,
                                           std::vector<LayerStats>* stats,
                                           std::vector<char>* voted) const {
  if (stats) stats->assign(layers_.size(), LayerStats());
  const std::size_t n = layers_.size();
  cache.layers.resize(n - 1);
  cache.output = SparseFeatureGrid();
  if (n == 1) {
    cache.score_input = in;
  } else {
    SparseFeatureGrid a, b;
    const SparseFeatureGrid* cur = &in;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      SparseFeatureGrid& dst = (i + 2 == n) ? cache.score_input : ((i % 2 == 0) ? a : b);
      layers_[i].forwardTrain(*cur, dst, cache.layers[i], stats ? &(*stats)[i] : nullptr);
      cur = &dst;
    }
  }
  cache.score_cells = cells;
  cache.at_cells = true;
  std::vector<float> scores = layers_.back().forwardAt(cache.score_input, cells, voted);
  if (stats) {
    LayerStats& s = stats->back();
    s.cells_in = cache.score_input.size();
    s.cells_out = s.cells_voted = cells.size();
  }
  return scores;
}

float Network::backwardAt(const NetworkCache& cache, const std::vector<float>& grad_scores,
                          NetworkGradients& grads, float l1_lambda) const {
  if (!cache.at_cells || cache.layers.size() + 1 != layers_.size())
    throw std::invalid_argument(
        "Network::backwardAt: cache is not from forwardTrainAt() of this network");
  if (!grads.matches(*this)) {
    if (grads.sized())
      throw std::invalid_argument("Network::backwardAt: gradients sized for another network");
    grads.reset(*this);
  }
  const std::size_t last = layers_.size() - 1;
  std::vector<float> g;
  std::vector<float>& gw = scratchWeights(layers_[last].weights().size());
  std::vector<float>& gb = scratchBiases(layers_[last].biases().size());
  layers_[last].backwardAt(cache.score_input, cache.score_cells, grad_scores,
                           last > 0 ? &g : nullptr, gw, gb);
  accumulate(gw, grads.weights(last));
  accumulate(gb, grads.biases(last));
  return backpropagate(cache, last, g, grads, l1_lambda);
}

float Network::backward(const NetworkCache& cache, const std::vector<float>& grad_output,
                        NetworkGradients& grads, float l1_lambda) const {
  if (cache.at_cells || cache.layers.size() != layers_.size())
    throw std::invalid_argument("Network::backward: cache is from a different network");
  if (!grads.matches(*this)) {
    if (grads.sized())
      throw std::invalid_argument("Network::backward: gradients sized for another network");
    grads.reset(*this);
  }
  std::vector<float> g = grad_output;
  return backpropagate(cache, layers_.size(), g, grads, l1_lambda);
}

float Network::backpropagate(const NetworkCache& cache, std::size_t end, std::vector<float>& g,
                             NetworkGradients& grads, float l1_lambda) const {
  float penalty = 0.0f;
  std::vector<float> gin;
  for (std::size_t i = end; i-- > 0;) {
    if (layers_[i].relu() && l1_lambda != 0.0f)
      penalty += layers_[i].l1Penalty(cache.layers[i], l1_lambda, g);
    std::vector<float>& gw = scratchWeights(layers_[i].weights().size());
    std::vector<float>& gb = scratchBiases(layers_[i].biases().size());
    layers_[i].backward(cache.layers[i], g, i > 0 ? &gin : nullptr, gw, gb);
    accumulate(gw, grads.weights(i));
    accumulate(gb, grads.biases(i));
    if (i > 0) g.swap(gin);
  }
  return penalty;
}

}  // namespace pcl_vote3deep
