// The score layer's exact pruning (SparseVotingConvolution::setScoreBound, src/engine/
// score_bound.h): forwardScores() with the bound returns bitwise the cells and scores of the
// unpruned layer and of the thresholded full forward pass, for both kernels, ReLU or not, signed
// or non-negative inputs, several output channels and thresholds at a returned score -- and it
// does skip columns (cells_scored < cells_voted) where the bound allows.
#include <gtest/gtest.h>

#include <random>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/score_threshold.h"

using namespace pcl_vote3deep;
using v3dtest::clusteredGrid;
using v3dtest::denseReference;
using v3dtest::key;
using v3dtest::templateWeights;

namespace {

struct BoundCase {
  KernelSize k;
  int cin, cout, channel;
  bool relu, positive;
  float bias;
};

class ScoreBoundExact : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { SparseVotingConvolution::forceGenericKernel(GetParam()); }
  void TearDown() override {
    SparseVotingConvolution::forceGenericKernel(false);
    SparseVotingConvolution::setScoreBound(false);
  }
};

TEST_P(ScoreBoundExact, PrunedScoresAreBitwiseTheUnprunedOnes) {
  const BoundCase cases[] = {
      {{23, 9, 9}, 8, 1, 0, false, true, -2.0f},  // the car's score layer
      {{3, 1, 7}, 8, 1, 0, false, true, -1.0f},   // the pedestrian's
      {{7, 1, 7}, 8, 1, 0, false, true, -1.0f},   // the cyclist's
      {{5, 3, 3}, 6, 1, 0, false, false, -0.5f},  // signed input (a one-layer network)
      {{7, 5, 3}, 8, 2, 1, false, true, -1.0f},   // two maps, the second thresholded
      {{5, 5, 5}, 8, 1, 0, true, true, -1.0f},    // ReLU: pruned only for thresholds >= 0
  };
  std::mt19937 rng(2027);
  std::size_t pruned_somewhere = 0;
  for (const BoundCase& bc : cases) {
    SparseVotingConvolution L(bc.cin, bc.cout, bc.k, bc.relu);
    templateWeights(L, rng, bc.bias);
    const SparseFeatureGrid in = clusteredGrid(rng, bc.cin, bc.positive);
    SparseFeatureGrid full;
    L.forward(in, full);
    std::vector<float> all;
    for (std::size_t r = 0; r < full.size(); ++r) all.push_back(full.row(r)[bc.channel]);
    std::sort(all.begin(), all.end());
    ASSERT_GT(all.size(), 100u);
    // Thresholds: below everything, quantiles, exactly at returned scores (ties: > is strict).
    std::vector<float> thresholds = {-1e30f,
                                     0.0f,
                                     all[all.size() / 2],
                                     all[all.size() * 9 / 10],
                                     all[all.size() - 3],
                                     all.back(),
                                     std::nextafter(all.back(), -1e30f),
                                     all.back() + 1.0f};
    for (const float thr : thresholds) {
      const std::string what = std::to_string(bc.k.x) + "x" + std::to_string(bc.k.y) + "x" +
                               std::to_string(bc.k.z) + " relu " + std::to_string(bc.relu) +
                               " thr " + std::to_string(thr);
      SparseVotingConvolution::setScoreBound(false);
      LayerStats off;
      const auto a = L.forwardScores(in, thr, bc.channel, &off);
      SparseVotingConvolution::setScoreBound(true);
      LayerStats on;
      const auto b = L.forwardScores(in, thr, bc.channel, &on);
      // forward() drops the ReLU's zero cells, which a negative threshold keeps.
      const bool comparable = !bc.relu || thr >= 0.0f;
      const auto ref = thresholdScores(full, bc.channel, thr);
      ASSERT_EQ(a.size(), b.size()) << what;
      if (comparable) {
        ASSERT_EQ(ref.size(), b.size()) << what;
      }
      for (std::size_t i = 0; i < b.size(); ++i) {
        ASSERT_EQ(a[i].cell, b[i].cell) << what;
        ASSERT_EQ(a[i].score, b[i].score) << what;  // bitwise: same float
        if (!comparable) continue;
        ASSERT_EQ(ref[i].cell, b[i].cell) << what;
        ASSERT_EQ(ref[i].score, b[i].score) << what;
      }
      EXPECT_EQ(on.cells_voted, off.cells_voted) << what;
      EXPECT_EQ(off.cells_scored, off.cells_voted) << what;
      EXPECT_LE(on.cells_scored, on.cells_voted) << what;
      EXPECT_GE(on.cells_scored, b.size()) << what;
      if (bc.relu && thr < 0.0f) {
        EXPECT_EQ(on.cells_scored, on.cells_voted) << what;
      }
      if (thr > all.back()) {
        EXPECT_TRUE(b.empty()) << what;
      }
      pruned_somewhere += on.cells_voted - on.cells_scored;
    }
    // The scores above a threshold also agree with the double-precision reference.
    const auto ref = denseReference(L, in);
    const float thr = all[all.size() * 9 / 10];
    for (const ScoredCell& c : L.forwardScores(in, thr, bc.channel)) {
      const auto it = ref.find(key(c.cell));
      ASSERT_NE(it, ref.end());
      EXPECT_NEAR(c.score, it->second[bc.channel], 1e-4 * (1.0 + std::fabs(c.score)));
    }
  }
  EXPECT_GT(pruned_somewhere, 0u);  // the bound is not vacuous
}

TEST_P(ScoreBoundExact, HighThresholdSkipsColumns) {
  std::mt19937 rng(5);
  SparseVotingConvolution L(8, 1, KernelSize{23, 9, 9}, false);
  templateWeights(L, rng, -2.0f);
  const SparseFeatureGrid in = clusteredGrid(rng, 8, true);
  SparseFeatureGrid full;
  L.forward(in, full);
  float top = -1e30f;
  for (std::size_t r = 0; r < full.size(); ++r) top = std::max(top, full.row(r)[0]);
  SparseVotingConvolution::setScoreBound(true);
  LayerStats st;
  const auto b = L.forwardScores(in, top - 1e-3f, 0, &st);
  ASSERT_FALSE(b.empty());
  EXPECT_LT(st.cells_scored, st.cells_voted);
  SparseVotingConvolution::setScoreBound(false);
  LayerStats plain;
  EXPECT_EQ(L.forwardScores(in, top - 1e-3f, 0, &plain).size(), b.size());
  EXPECT_EQ(plain.cells_scored, plain.cells_voted);
}

INSTANTIATE_TEST_SUITE_P(Kernels, ScoreBoundExact, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("generic") : std::string("fastest");
                         });

}  // namespace
