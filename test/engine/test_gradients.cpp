// Finite-difference checks of SparseVotingConvolution::backward, the L1 penalty and
// Network::backward with the hinge loss.
#include <gtest/gtest.h>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/network.h"
#include "pcl_vote3deep/training/hinge_loss.h"

using namespace pcl_vote3deep;
using v3dtest::randomGrid;
using v3dtest::randomizeLayer;

namespace {

double coef(const CellCoord& c, int o) {
  std::uint64_t k = packCellCoord(c) * 0x9E3779B97F4A7C15ULL +
                    static_cast<std::uint64_t>(o) * 0x632BE59BD9B4E019ULL;
  k ^= k >> 29;
  k *= 0xBF58476D1CE4E5B9ULL;
  k ^= k >> 32;
  return static_cast<double>(k % 2001) / 1000.0 - 1.0;
}

// ReLU activation pattern of a forward pass: the loss is smooth between two parameter values
// with the same pattern, so finite differences are only compared there (a ReLU kink inside the
// difference interval makes the numerical derivative meaningless, not the analytic one wrong).
std::vector<char> pattern(const LayerCache& c) {
  std::vector<char> p(c.pre_activation.size() + 1);
  for (std::size_t i = 0; i < c.pre_activation.size(); ++i) p[i] = c.pre_activation[i] > 0.0f;
  p.back() = static_cast<char>(c.cells_voted % 127);
  return p;
}

/// How many finite-difference comparisons a check made, and how many it skipped at a ReLU kink.
struct Comparisons {
  int compared = 0, skipped = 0;
};

// Loss = sum coef(cell, o) * h(cell, o) + L1 penalty.
double layerLoss(const SparseVotingConvolution& L, const SparseFeatureGrid& in, float lambda,
                 std::vector<char>* pat = nullptr) {
  SparseFeatureGrid out;
  LayerCache cache;
  L.forwardTrain(in, out, cache);
  if (pat) *pat = pattern(cache);
  double loss = 0.0;
  for (std::size_t r = 0; r < out.size(); ++r)
    for (int o = 0; o < out.channels(); ++o) loss += coef(out.coord(r), o) * out.row(r)[o];
  std::vector<float> dummy;
  loss += L.l1Penalty(cache, lambda, dummy);
  return loss;
}

void checkClose(Comparisons& n, double analytic, double numeric, const std::string& what,
                bool smooth) {
  if (!smooth) {
    ++n.skipped;
    return;
  }
  ++n.compared;
  const double tol = 1e-2 * std::max(1.0, std::fabs(numeric)) + 1e-3;
  EXPECT_NEAR(analytic, numeric, tol) << what;
}

Comparisons checkLayer(KernelSize k, int cin, int cout, bool relu, float lambda, unsigned seed) {
  Comparisons n;
  std::mt19937 rng(seed);
  SparseVotingConvolution L(cin, cout, k, relu);
  randomizeLayer(L, rng, 0.2f);
  SparseFeatureGrid in = randomGrid(rng, cin, 25, CellCoord{-4, -3, -2}, CellCoord{3, 4, 2});
  SparseFeatureGrid out;
  LayerCache cache;
  L.forwardTrain(in, out, cache);
  std::vector<float> g(out.size() * cout);
  for (std::size_t r = 0; r < out.size(); ++r)
    for (int o = 0; o < cout; ++o) g[r * cout + o] = static_cast<float>(coef(out.coord(r), o));
  L.l1Penalty(cache, lambda, g);
  std::vector<float> gin, gw, gb;
  L.backward(cache, g, &gin, gw, gb);
  EXPECT_EQ(gin.size(), in.size() * cin);
  if (gin.size() != in.size() * cin) return n;
  const std::string tag = std::to_string(k.x) + "x" + std::to_string(k.y) + "x" +
                          std::to_string(k.z) + " " + std::to_string(cin) + "->" +
                          std::to_string(cout) + (relu ? " relu" : "") +
                          " l1=" + std::to_string(lambda);
  const float eps = 1e-3f;
  const std::vector<char> base = pattern(cache);
  std::vector<char> pp, pm;
  std::uniform_int_distribution<std::size_t> pw(0, L.weights().size() - 1);
  for (int t = 0; t < 12; ++t) {
    const std::size_t i = pw(rng);
    SparseVotingConvolution P = L;
    P.weights()[i] += eps;
    const double lp = layerLoss(P, in, lambda, &pp);
    P.weights()[i] -= 2 * eps;
    const double lm = layerLoss(P, in, lambda, &pm);
    checkClose(n, gw[i], (lp - lm) / (2 * eps), tag + " weight " + std::to_string(i),
               pp == base && pm == base);
  }
  for (int o = 0; o < cout; ++o) {
    SparseVotingConvolution P = L;
    P.biases()[o] = L.biases()[o] + eps;
    const double lp = layerLoss(P, in, lambda, &pp);
    P.biases()[o] = L.biases()[o] - eps;
    const double lm = layerLoss(P, in, lambda, &pm);
    checkClose(n, gb[o], (lp - lm) / (2 * eps), tag + " bias " + std::to_string(o),
               pp == base && pm == base);
  }
  std::uniform_int_distribution<std::size_t> pr(0, in.size() - 1);
  for (int t = 0; t < 10; ++t) {
    const std::size_t r = pr(rng);
    const int c = static_cast<int>(rng() % cin);
    SparseFeatureGrid P = in;
    P.row(r)[c] += eps;
    const double lp = layerLoss(L, P, lambda, &pp);
    P.row(r)[c] -= 2 * eps;
    const double lm = layerLoss(L, P, lambda, &pm);
    checkClose(n, gin[r * cin + c], (lp - lm) / (2 * eps), tag + " input " + std::to_string(r),
               pp == base && pm == base);
  }
  return n;
}

TEST(Gradients, LinearLayer) { checkLayer(KernelSize{3, 3, 3}, 3, 2, false, 0.0f, 1); }
TEST(Gradients, ComparedMostPoints) {
  // One ReLU case: kinks must not make most finite-difference comparisons skip.
  const Comparisons n = checkLayer(KernelSize{3, 3, 3}, 4, 5, true, 0.2f, 11);
  EXPECT_GT(n.compared, 2 * n.skipped);
}
TEST(Gradients, ReluLayer) { checkLayer(KernelSize{3, 3, 3}, 4, 5, true, 0.0f, 2); }
TEST(Gradients, AnisotropicReluLayerWithL1) {
  checkLayer(KernelSize{5, 3, 1}, 2, 3, true, 0.5f, 3);
}
TEST(Gradients, LargeKernelSingleOutput) { checkLayer(KernelSize{7, 5, 3}, 8, 1, false, 0.0f, 4); }
TEST(Gradients, OneByOneWithL1) { checkLayer(KernelSize{1, 1, 1}, 6, 8, true, 1.0f, 5); }

TEST(Gradients, L1PenaltyValue) {
  SparseVotingConvolution L(1, 2, KernelSize{1, 1, 1}, true);
  L.weights() = {1.0f, -1.0f};
  SparseFeatureGrid in(1);
  in.row(in.addCell(CellCoord{0, 0, 0}))[0] = 2.0f;
  in.row(in.addCell(CellCoord{1, 0, 0}))[0] = -3.0f;
  SparseFeatureGrid out;
  LayerCache cache;
  L.forwardTrain(in, out, cache);
  std::vector<float> g;
  const float p = L.l1Penalty(cache, 0.1f, g);
  EXPECT_NEAR(p, 0.1f * (2.0f + 3.0f) / 2.0f, 1e-6f);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_FLOAT_EQ(g[0] + g[1] + g[2] + g[3], 2 * 0.05f);
}

TEST(Gradients, HingeLoss) {
  float g = 0;
  EXPECT_FLOAT_EQ(hingeLoss(0.3f, 1, &g), 0.7f);
  EXPECT_FLOAT_EQ(g, -1.0f);
  EXPECT_FLOAT_EQ(hingeLoss(0.3f, -1, &g), 1.3f);
  EXPECT_FLOAT_EQ(g, 1.0f);
  EXPECT_FLOAT_EQ(hingeLoss(1.5f, 1, &g), 0.0f);
  EXPECT_FLOAT_EQ(g, 0.0f);
  EXPECT_FLOAT_EQ(hingeLoss(-2.0f, -1, &g), 0.0f);
}

// Network on a crop: hinge loss of the centre cell's score plus the L1 penalty.
double networkLoss(const Network& net, const SparseFeatureGrid& crop, const CellCoord& centre,
                   int label, float lambda, NetworkGradients* grads, std::vector<char>* pat) {
  NetworkCache cache;
  const SparseFeatureGrid& out = net.forwardTrain(crop, cache);
  if (pat) {
    pat->clear();
    for (const LayerCache& c : cache.layers) {
      const auto p = pattern(c);
      pat->insert(pat->end(), p.begin(), p.end());
    }
  }
  const std::int64_t r = out.find(centre);
  const float score = r >= 0 ? out.row(r)[0] : 0.0f;
  float dscore = 0.0f;
  double loss = hingeLoss(score, label, &dscore);
  std::vector<float> g(out.size(), 0.0f);
  if (r >= 0) g[r] = dscore;
  NetworkGradients tmp;
  loss += net.backward(cache, g, grads ? *grads : tmp, lambda);
  if (pat) pat->push_back(static_cast<char>(loss > 0.0));
  return loss;
}

TEST(Gradients, ThreeLayerNetworkWithHingeLossAndL1) {
  ModelDescription d;
  d.name = "test";
  d.input_channels = 3;
  d.layers = {{KernelSize{3, 3, 3}, 4, true},
              {KernelSize{3, 3, 1}, 3, true},
              {KernelSize{5, 3, 3}, 1, false}};
  Network net(d);
  net.initializeHe(7);
  std::mt19937 rng(3);
  for (auto& p : net.parameters())
    if (p.is_bias)
      for (std::size_t i = 0; i < p.size; ++i) p.data[i] = -0.05f * static_cast<float>(rng() % 3);
  SparseFeatureGrid crop =
      randomGrid(rng, 3, 40, CellCoord{-4, -3, -2}, CellCoord{4, 3, 2}, /*positive=*/true);
  const CellCoord centre{0, 0, 0};
  for (int label : {1, -1}) {
    const float lambda = 0.3f;
    NetworkGradients grads;
    grads.reset(net);
    std::vector<char> base, pp, pm;
    const double loss = networkLoss(net, crop, centre, label, lambda, &grads, &base);
    ASSERT_GT(loss, 0.0);
    const float eps = 1e-3f;
    Comparisons n;
    for (std::size_t li = 0; li < net.numLayers(); ++li) {
      for (int t = 0; t < 8; ++t) {
        const bool bias = t == 0;
        auto& vec = bias ? net.layer(li).biases() : net.layer(li).weights();
        const std::size_t i = rng() % vec.size();
        const float orig = vec[i];
        vec[i] = orig + eps;
        const double lp = networkLoss(net, crop, centre, label, lambda, nullptr, &pp);
        vec[i] = orig - eps;
        const double lm = networkLoss(net, crop, centre, label, lambda, nullptr, &pm);
        vec[i] = orig;
        const double an = bias ? grads.biases(li)[i] : grads.weights(li)[i];
        checkClose(
            n, an, (lp - lm) / (2 * eps),
            "layer " + std::to_string(li) + (bias ? " bias " : " weight ") + std::to_string(i),
            pp == base && pm == base);
      }
    }
    EXPECT_GE(n.compared, 16);
  }
}

}  // namespace

namespace {

TEST(Gradients, ForwardAtMatchesForward) {
  std::mt19937 rng(31);
  SparseVotingConvolution L(5, 3, KernelSize{5, 3, 3}, true);
  randomizeLayer(L, rng, 0.2f);
  SparseFeatureGrid in =
      randomGrid(rng, 5, 60, CellCoord{-6, -5, -3}, CellCoord{6, 5, 3}, false, true);
  SparseFeatureGrid out;
  L.forward(in, out);
  std::vector<CellCoord> cells;
  for (std::size_t r = 0; r < out.size(); r += 7) cells.push_back(out.coord(r));
  cells.push_back(CellCoord{100, 0, 0});  // no votes
  std::vector<char> voted;
  const auto v = L.forwardAt(in, cells, &voted);
  for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
    EXPECT_TRUE(voted[i]);
    const auto r = out.find(cells[i]);
    for (int o = 0; o < 3; ++o) EXPECT_NEAR(v[i * 3 + o], out.row(r)[o], 1e-5f);
  }
  EXPECT_FALSE(voted.back());
  for (int o = 0; o < 3; ++o) EXPECT_EQ(v[v.size() - 3 + o], std::max(0.0f, L.biases()[o]));
  // large input: the hash look-up path
  SparseFeatureGrid big = randomGrid(rng, 5, 900, CellCoord{-20, -20, -3}, CellCoord{20, 20, 3});
  L.forward(big, out);
  cells.assign({out.coord(0), out.coord(out.size() / 2), out.coord(out.size() - 1)});
  const auto vb = L.forwardAt(big, cells);
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (int o = 0; o < 3; ++o) EXPECT_NEAR(vb[i * 3 + o], out.row(out.find(cells[i]))[o], 1e-5f);
}

TEST(Gradients, CropTrainingPathEqualsFullBackward) {
  // forwardTrainAt/backwardAt (score layer only at the centre) must give the same loss gradient
  // as forwardTrain/backward on the whole dilated score grid with the gradient at the centre.
  for (char m : {'A', 'B', 'D'}) {
    Network net(paperModel(m, KernelSize{9, 7, 7}, 4, 3));
    net.initializeHe(11);
    std::mt19937 rng(12);
    for (auto& p : net.parameters())
      if (p.is_bias)
        for (std::size_t i = 0; i < p.size; ++i) p.data[i] = -0.02f * static_cast<float>(rng() % 4);
    SparseFeatureGrid crop =
        randomGrid(rng, 3, 60, CellCoord{-4, -3, -3}, CellCoord{4, 3, 3}, true);
    const std::vector<CellCoord> centre = {CellCoord{0, 0, 0}, CellCoord{1, -1, 0}};
    const float lambda = 0.2f;
    NetworkCache ca;
    std::vector<char> voted;
    const std::vector<float> s = net.forwardTrainAt(crop, centre, ca, nullptr, &voted);
    ASSERT_TRUE(voted[0] && voted[1]);
    std::vector<float> gs(2);
    hingeLoss(s[0], 1, &gs[0]);
    hingeLoss(s[1], -1, &gs[1]);
    NetworkGradients ga;
    const float pa = net.backwardAt(ca, gs, ga, lambda);

    NetworkCache cb;
    const SparseFeatureGrid& out = net.forwardTrain(crop, cb);
    std::vector<float> g(out.size(), 0.0f);
    for (std::size_t i = 0; i < 2; ++i) {
      const auto r = out.find(centre[i]);
      ASSERT_GE(r, 0);
      EXPECT_NEAR(out.row(r)[0], s[i], 1e-5f);
      g[r] = gs[i];
    }
    NetworkGradients gb;
    const float pb = net.backward(cb, g, gb, lambda);
    EXPECT_NEAR(pa, pb, 1e-6f);
    for (std::size_t l = 0; l < net.numLayers(); ++l) {
      for (std::size_t k = 0; k < ga.weights(l).size(); ++k)
        ASSERT_NEAR(ga.weights(l)[k], gb.weights(l)[k],
                    1e-4f * std::max(1.0f, std::fabs(gb.weights(l)[k])))
            << m << " layer " << l << " weight " << k;
      for (std::size_t k = 0; k < ga.biases(l).size(); ++k)
        ASSERT_NEAR(ga.biases(l)[k], gb.biases(l)[k], 1e-4f) << m << " layer " << l;
    }
    EXPECT_THROW(net.backward(ca, g, gb), std::invalid_argument);
    EXPECT_THROW(net.backwardAt(cb, gs, gb), std::invalid_argument);
  }
}

}  // namespace
