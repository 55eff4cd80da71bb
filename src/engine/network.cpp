#include "pcl_vote3deep/engine/network.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

namespace {
std::string kernelText(const KernelSize& k) {
  return std::to_string(k.x) + "x" + std::to_string(k.y) + "x" + std::to_string(k.z);
}
}  // namespace

KernelSize ModelDescription::receptiveField() const {
  KernelSize rf{1, 1, 1};
  for (const LayerDescription& l : layers) {
    rf.x += l.kernel.x - 1;
    rf.y += l.kernel.y - 1;
    rf.z += l.kernel.z - 1;
  }
  return rf;
}

void ModelDescription::validate() const {
  const std::string who = "ModelDescription '" + name + "': ";
  if (input_channels <= 0)
    throw std::invalid_argument(who + "input_channels must be positive, got " +
                                std::to_string(input_channels));
  if (layers.empty()) throw std::invalid_argument(who + "no layers");
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const LayerDescription& l = layers[i];
    const std::string at = who + "layer " + std::to_string(i) + ": ";
    for (int k : {l.kernel.x, l.kernel.y, l.kernel.z})
      if (k <= 0 || k % 2 == 0 || k > 255)
        throw std::invalid_argument(at + "kernel " + kernelText(l.kernel) +
                                    " must have odd sizes in [1, 255]");
    if (l.out_channels <= 0)
      throw std::invalid_argument(at + "out_channels must be positive, got " +
                                  std::to_string(l.out_channels));
  }
  if (layers.back().relu)
    throw std::invalid_argument(who + "the last (score) layer must be linear (no ReLU)");
  if (layers.back().out_channels != 1)
    throw std::invalid_argument(who + "the last (score) layer must have 1 output channel, got " +
                                std::to_string(layers.back().out_channels));
}

ObjectBox defaultClassBox(const std::string& class_name) {
  std::string c;
  for (char ch : class_name) c += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (c == "car") return ObjectBox{4.5f, 1.9f, 1.7f};
  if (c == "pedestrian") return ObjectBox{1.0f, 0.9f, 1.9f};
  if (c == "cyclist") return ObjectBox{1.9f, 0.9f, 1.9f};
  throw std::invalid_argument("defaultClassBox: no default box for class '" + class_name +
                              "' (known: Car, Pedestrian, Cyclist)");
}

KernelSize receptiveFieldForBox(const ObjectBox& box, float cell_size, float margin_cells) {
  if (!(cell_size > 0.0f) || !std::isfinite(cell_size))
    throw std::invalid_argument("receptiveFieldForBox: cell size must be positive");
  if (!(margin_cells >= 0.0f))
    throw std::invalid_argument("receptiveFieldForBox: margin must be >= 0");
  auto axis = [&](float size, const char* name) {
    if (!(size > 0.0f) || !std::isfinite(size))
      throw std::invalid_argument(std::string("receptiveFieldForBox: box ") + name +
                                  " must be positive");
    const double cells = static_cast<double>(size) / cell_size + margin_cells;
    int n = static_cast<int>(std::ceil(cells - 1e-6));
    if (n < 1) n = 1;
    if (n % 2 == 0) ++n;
    return n;
  };
  return KernelSize{axis(box.length, "length"), axis(box.width, "width"),
                    axis(box.height, "height")};
}

ModelDescription paperModel(char model, const KernelSize& total_rf, int hidden_filters,
                            int input_channels) {
  std::vector<int> hidden;
  switch (std::toupper(static_cast<unsigned char>(model))) {
    case 'A':
      break;
    case 'B':
      hidden = {3};
      break;
    case 'C':
      hidden = {5};
      break;
    case 'D':
      hidden = {3, 3};
      break;
    case 'E':
      hidden = {5, 3};
      break;
    default:
      throw std::invalid_argument(std::string("paperModel: unknown model '") + model +
                                  "' (Table I has A-E)");
  }
  if (hidden_filters <= 0)
    throw std::invalid_argument("paperModel: hidden_filters must be positive");
  ModelDescription d;
  d.name = std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(model))));
  d.input_channels = input_channels;
  KernelSize last = total_rf;
  for (int k : hidden) {
    d.layers.push_back(LayerDescription{KernelSize{k, k, k}, hidden_filters, true});
    last.x -= k - 1;
    last.y -= k - 1;
    last.z -= k - 1;
  }
  if (last.x < 1 || last.y < 1 || last.z < 1 || last.x % 2 == 0 || last.y % 2 == 0 ||
      last.z % 2 == 0)
    throw std::invalid_argument("paperModel: receptive field " + kernelText(total_rf) +
                                " is too small or even for model " + d.name);
  d.layers.push_back(LayerDescription{last, 1, false});
  d.validate();
  return d;
}

ModelDescription paperModel(char model, const ObjectBox& box, float cell_size, int hidden_filters,
                            int input_channels) {
  return paperModel(model, receptiveFieldForBox(box, cell_size), hidden_filters, input_channels);
}

void NetworkGradients::reset(const Network& net) {
  weights.resize(net.numLayers());
  biases.resize(net.numLayers());
  for (std::size_t i = 0; i < net.numLayers(); ++i) {
    weights[i].assign(net.layer(i).weights().size(), 0.0f);
    biases[i].assign(net.layer(i).biases().size(), 0.0f);
  }
}

void NetworkGradients::add(const NetworkGradients& o) {
  if (weights.empty()) {
    *this = o;
    return;
  }
  if (o.weights.size() != weights.size())
    throw std::invalid_argument("NetworkGradients::add: shape mismatch");
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (o.weights[i].size() != weights[i].size() || o.biases[i].size() != biases[i].size())
      throw std::invalid_argument("NetworkGradients::add: shape mismatch");
    for (std::size_t k = 0; k < weights[i].size(); ++k) weights[i][k] += o.weights[i][k];
    for (std::size_t k = 0; k < biases[i].size(); ++k) biases[i][k] += o.biases[i][k];
  }
}

void NetworkGradients::scale(float s) {
  for (auto& v : weights)
    for (float& x : v) x *= s;
  for (auto& v : biases)
    for (float& x : v) x *= s;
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

std::vector<ScoredCell> Network::forwardScores(const SparseFeatureGrid& in, float threshold,
                                               std::vector<LayerStats>* stats) const {
  if (stats) stats->assign(layers_.size(), LayerStats());
  SparseFeatureGrid a, b;
  const SparseFeatureGrid* cur = &in;
  for (std::size_t i = 0; i + 1 < layers_.size(); ++i) {
    SparseFeatureGrid& dst = (i % 2 == 0) ? a : b;
    layers_[i].forward(*cur, dst, stats ? &(*stats)[i] : nullptr);
    cur = &dst;
  }
  return layers_.back().forwardScores(*cur, threshold, 0, stats ? &stats->back() : nullptr);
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
  if (grads.weights.size() != layers_.size()) grads.reset(*this);
  const std::size_t last = layers_.size() - 1;
  std::vector<float> g;
  layers_[last].backwardAt(cache.score_input, cache.score_cells, grad_scores,
                           last > 0 ? &g : nullptr, grads.weights[last], grads.biases[last]);
  return backpropagate(cache, last, g, grads, l1_lambda);
}

float Network::backward(const NetworkCache& cache, const std::vector<float>& grad_output,
                        NetworkGradients& grads, float l1_lambda) const {
  if (cache.at_cells || cache.layers.size() != layers_.size())
    throw std::invalid_argument("Network::backward: cache is from a different network");
  if (grads.weights.size() != layers_.size()) grads.reset(*this);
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
    layers_[i].backward(cache.layers[i], g, i > 0 ? &gin : nullptr, grads.weights[i],
                        grads.biases[i]);
    if (i > 0) g.swap(gin);
  }
  return penalty;
}

}  // namespace pcl_vote3deep
