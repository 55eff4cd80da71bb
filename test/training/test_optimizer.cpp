// The contiguous gradient buffer (finite differences through flatParameters order) and the SGD
// optimiser against a straightforward reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pcl_vote3deep/training/hinge_loss.h"
#include "pcl_vote3deep/training/sgd_optimizer.h"

using namespace pcl_vote3deep;

namespace {

SparseFeatureGrid randomCrop(std::mt19937& rng, int channels, int cells, int half) {
  SparseFeatureGrid g(channels);
  std::uniform_int_distribution<int> c(-half, half);
  std::uniform_real_distribution<float> v(0.05f, 1.0f);
  while (static_cast<int>(g.size()) < cells) {
    const CellCoord cc{c(rng), c(rng), c(rng) / 2};
    if (g.contains(cc)) continue;
    const std::size_t r = g.addCell(cc);
    for (int k = 0; k < channels; ++k) g.row(r)[k] = v(rng);
  }
  return g;
}

// Hinge loss at the centre + L1 penalty, and its gradient if asked.
double cropLoss(const Network& net, const SparseFeatureGrid& crop, int label, float lambda,
                NetworkGradients* grads) {
  NetworkCache cache;
  const std::vector<float> s = net.forwardTrainAt(crop, {CellCoord{0, 0, 0}}, cache);
  std::vector<float> g(1);
  double loss = hingeLoss(s[0], label, &g[0]);
  NetworkGradients tmp;
  loss += net.backwardAt(cache, g, grads ? *grads : tmp, lambda);
  return loss;
}

}  // namespace

TEST(GradientBuffer, LayoutIsFlatParameters) {
  Network net(paperModel('D', KernelSize{9, 7, 7}, 3, 2));
  NetworkGradients g(net);
  ASSERT_EQ(g.size(), net.parameterCount());
  std::size_t k = 0;
  for (std::size_t l = 0; l < net.numLayers(); ++l) {
    EXPECT_EQ(g.weights(l).data, g.values().data() + k);
    k += net.layer(l).weights().size();
    EXPECT_EQ(g.biases(l).data, g.values().data() + k);
    k += net.layer(l).biases().size();
  }
  EXPECT_EQ(k, g.size());
  Network other(paperModel('B', KernelSize{9, 7, 7}, 3, 2));
  NetworkCache cache;
  std::mt19937 rng(1);
  const SparseFeatureGrid crop = randomCrop(rng, 2, 20, 3);
  other.forwardTrainAt(crop, {CellCoord{0, 0, 0}}, cache);
  EXPECT_THROW(other.backwardAt(cache, {1.0f}, g), std::invalid_argument);
}

TEST(GradientBuffer, MatchesFiniteDifferencesInFlatOrder) {
  for (char m : {'B', 'D'}) {
    Network net(paperModel(m, KernelSize{9, 7, 5}, 3, 2));
    net.initializeHe(5);
    std::mt19937 rng(9);
    std::vector<float> p = net.flatParameters();
    for (const ParameterBlock& b : net.parameters())
      if (b.is_bias)
        for (std::size_t i = 0; i < b.size; ++i) b.data[i] = -0.01f * (rng() % 5);
    const SparseFeatureGrid crop = randomCrop(rng, 2, 50, 4);
    for (int label : {1, -1}) {
      NetworkGradients grads;
      const double base = cropLoss(net, crop, label, 0.1f, &grads);
      if (base == 0.0) continue;
      ASSERT_EQ(grads.size(), net.parameterCount());
      p = net.flatParameters();
      int compared = 0;
      for (int t = 0; t < 40; ++t) {
        const std::size_t k = rng() % p.size();
        const float eps = 1e-3f;
        std::vector<float> q = p;
        q[k] = p[k] + eps;
        net.setFlatParameters(q);
        const double lp = cropLoss(net, crop, label, 0.1f, nullptr);
        q[k] = p[k] - eps;
        net.setFlatParameters(q);
        const double lm = cropLoss(net, crop, label, 0.1f, nullptr);
        net.setFlatParameters(p);
        const double numeric = (lp - lm) / (2 * eps);
        // Skip differences across a ReLU or hinge kink (the three points are not collinear).
        if (std::fabs((lp - base) - (base - lm)) > 1e-4) continue;
        ++compared;
        EXPECT_NEAR(grads.values()[k], numeric, 2e-2 * std::max(1.0, std::fabs(numeric)))
            << "model " << m << " parameter " << k;
      }
      EXPECT_GE(compared, 20);
    }
  }
}

TEST(SgdOptimizer, StepMatchesReference) {
  Network net(paperModel('B', KernelSize{7, 5, 5}, 3, 2));
  net.initializeHe(3);
  std::mt19937 rng(4);
  std::normal_distribution<float> n(0.0f, 1.0f);
  SgdOptions o;  // paper defaults
  EXPECT_FLOAT_EQ(o.learning_rate, 1e-3f);
  EXPECT_FLOAT_EQ(o.momentum, 0.9f);
  EXPECT_FLOAT_EQ(o.weight_decay, 1e-4f);
  o.learning_rate = 0.05f;  // large enough for biases to cross 0
  SgdOptimizer sgd(o);
  std::vector<float> w = net.flatParameters(), v(w.size(), 0.0f);
  std::vector<char> is_bias;
  for (const ParameterBlock& b : net.parameters()) is_bias.insert(is_bias.end(), b.size, b.is_bias);
  for (int step = 0; step < 5; ++step) {
    NetworkGradients g(net);
    for (float& x : g.values()) x = n(rng);
    sgd.step(net, g);
    for (std::size_t k = 0; k < w.size(); ++k) {
      const float d = g.values()[k] + (is_bias[k] ? 0.0f : o.weight_decay * w[k]);
      v[k] = o.momentum * v[k] - o.learning_rate * d;
      w[k] += v[k];
      if (is_bias[k] && w[k] > 0.0f) w[k] = 0.0f;
    }
    const std::vector<float> got = net.flatParameters();
    for (std::size_t k = 0; k < w.size(); ++k) ASSERT_FLOAT_EQ(got[k], w[k]) << k;
  }
  int zero_biases = 0;
  for (std::size_t k = 0; k < w.size(); ++k)
    if (is_bias[k]) {
      EXPECT_LE(w[k], 0.0f);
      zero_biases += w[k] == 0.0f;
    }
  EXPECT_GT(zero_biases, 0);  // the projection was exercised
  EXPECT_EQ(sgd.steps(), 5u);
  EXPECT_THROW(SgdOptimizer(SgdOptions{0.0f, 0.9f, 1e-4f}), std::invalid_argument);
  EXPECT_THROW(SgdOptimizer(SgdOptions{1e-3f, 1.0f, 1e-4f}), std::invalid_argument);
}
