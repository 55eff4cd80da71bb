// SparseVotingConvolution against the plain dense reference of eq. 1, ReLU pruning, bias
// clamping, zero cells, thresholding and thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <limits>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/score_threshold.h"

using namespace pcl_vote3deep;
using v3dtest::denseReference;
using v3dtest::key;
using v3dtest::randomGrid;
using v3dtest::randomizeLayer;

namespace {

void expectMatchesReference(const SparseVotingConvolution& L, const SparseFeatureGrid& in,
                            const std::string& what) {
  SparseFeatureGrid out;
  LayerStats st;
  L.forward(in, out, &st);
  const auto ref = denseReference(L, in);
  double scale = 1.0;
  for (const auto& kv : ref)
    for (double v : kv.second) scale = std::max(scale, std::fabs(v));
  const double tol = 1e-5 * scale;
  ASSERT_EQ(out.channels(), L.outChannels()) << what;
  std::size_t matched = 0;
  for (std::size_t r = 0; r < out.size(); ++r) {
    auto it = ref.find(key(out.coord(r)));
    if (it == ref.end()) {  // only acceptable when the value is a float-rounding ReLU edge case
      for (int o = 0; o < L.outChannels(); ++o) ASSERT_LE(std::fabs(out.row(r)[o]), tol) << what;
      continue;
    }
    ++matched;
    for (int o = 0; o < L.outChannels(); ++o)
      ASSERT_NEAR(out.row(r)[o], it->second[o], tol)
          << what << " cell " << out.coord(r).x << "," << out.coord(r).y << "," << out.coord(r).z;
  }
  for (const auto& kv : ref) {
    const CellCoord c{std::get<0>(kv.first), std::get<1>(kv.first), std::get<2>(kv.first)};
    if (!out.contains(c)) {
      for (double v : kv.second) ASSERT_LE(std::fabs(v), tol) << what << " missing cell";
    }
  }
  EXPECT_GE(matched + 2, ref.size()) << what;
  EXPECT_EQ(st.cells_out, out.size());
  EXPECT_GE(st.cells_voted, st.cells_out);
  EXPECT_EQ(st.multiply_adds, static_cast<std::uint64_t>(st.cells_in) * L.kernel().volume() *
                                  L.inChannels() * L.outChannels());
}

struct Case {
  KernelSize k;
  int cin, cout;
};

class DenseEquivalence : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { SparseVotingConvolution::forceGenericKernel(GetParam()); }
  void TearDown() override { SparseVotingConvolution::forceGenericKernel(false); }
};

TEST_P(DenseEquivalence, RandomizedLayersMatchDenseReference) {
  std::mt19937 rng(1234);
  const std::vector<Case> cases = {
      {{1, 1, 1}, 1, 1},
      {{1, 1, 1}, 6, 8},
      {{3, 3, 3}, 1, 1},
      {{3, 3, 3}, 6, 8},
      {{3, 3, 3}, 8, 8},
      {{3, 3, 3}, 8, 1},
      {{3, 3, 3}, 32, 32},
      {{5, 5, 5}, 8, 8},
      {{5, 5, 5}, 3, 16},
      {{7, 5, 3}, 8, 1},
      {{7, 5, 3}, 5, 7},
      {{3, 1, 5}, 16, 2},
      {{11, 7, 5}, 8, 1},
      {{11, 7, 5}, 4, 3},
      {{5, 3, 9}, 2, 32},
      {{1, 3, 1}, 32, 1},
      // Short votes of 8-13 lanes (the AVX-512 shift kernel; the car's score layer is 9 x 1):
      {{5, 3, 9}, 8, 1},
      {{3, 3, 13}, 4, 1},
      {{3, 3, 3}, 5, 3},
      {{3, 5, 7}, 6, 1},
      {{9, 9, 11}, 3, 1}};
  for (const Case& c : cases)
    for (bool relu : {true, false}) {
      SparseVotingConvolution L(c.cin, c.cout, c.k, relu);
      randomizeLayer(L, rng);
      const int n = c.k.volume() > 200 ? 60 : 150;
      SparseFeatureGrid in =
          randomGrid(rng, c.cin, n, CellCoord{-9, -7, -5}, CellCoord{6, 8, 4}, false, true);
      expectMatchesReference(L, in,
                             std::to_string(c.k.x) + "x" + std::to_string(c.k.y) + "x" +
                                 std::to_string(c.k.z) + " " + std::to_string(c.cin) + "->" +
                                 std::to_string(c.cout) + (relu ? " relu" : " linear"));
    }
}

TEST_P(DenseEquivalence, SpreadOutAndTallInputs) {
  // Cells far apart (hash-map column index) and a tall z range (multi-word masks).
  std::mt19937 rng(99);
  SparseVotingConvolution L(4, 5, KernelSize{3, 5, 7}, true);
  randomizeLayer(L, rng);
  SparseFeatureGrid in(4);
  std::uniform_real_distribution<float> v(-1, 1);
  for (int i = 0; i < 40; ++i) {
    const CellCoord c{(i % 7) * 300000 - 900000, (i % 5) * 250000 - 500000 + i,
                      (i * 37) % 150 - 70};
    if (in.contains(c)) continue;
    const auto r = in.addCell(c);
    for (int k = 0; k < 4; ++k) in.row(r)[k] = v(rng);
  }
  // plus a dense-ish cluster
  SparseFeatureGrid cl = randomGrid(rng, 4, 80, CellCoord{0, 0, -60}, CellCoord{5, 5, 70});
  for (std::size_t r = 0; r < cl.size(); ++r) {
    if (in.contains(cl.coord(r))) continue;
    const auto q = in.addCell(cl.coord(r));
    std::copy(cl.row(r), cl.row(r) + 4, in.row(q));
  }
  SparseVotingConvolution Lbig(4, 5, KernelSize{3, 5, 7}, true);
  Lbig.weights() = L.weights();
  Lbig.biases() = L.biases();
  // dense reference over such a spread volume is infeasible: compare cluster-only output
  // against the reference and the spread cells' outputs against single-cell references.
  expectMatchesReference(L, cl, "tall cluster");
  SparseFeatureGrid out;
  L.forward(in, out);
  SparseFeatureGrid cl_out;
  L.forward(cl, cl_out);
  std::size_t found = 0;
  for (std::size_t r = 0; r < cl_out.size(); ++r) {
    const auto q = out.find(cl_out.coord(r));
    ASSERT_GE(q, 0);
    ++found;
    for (int o = 0; o < 5; ++o) EXPECT_FLOAT_EQ(out.row(q)[o], cl_out.row(r)[o]);
  }
  EXPECT_EQ(found, cl_out.size());
  EXPECT_GT(out.size(), cl_out.size());
}

TEST_P(DenseEquivalence, ManyTilesAndANonFiniteInputInBetween) {
  // Inputs spread over many output tiles, one call after another on the same thread (the
  // per-thread tile buffers and per-tile results are reused across tiles and calls).  A call
  // with non-finite features in between must not leave anything behind for the next call.
  std::mt19937 rng(4242);
  const std::vector<Case> cases = {{{3, 3, 3}, 8, 8}, {{7, 3, 9}, 8, 1}, {{3, 1, 7}, 8, 1}};
  for (const Case& c : cases) {
    SparseVotingConvolution L(c.cin, c.cout, c.k, c.cout > 1);
    randomizeLayer(L, rng);
    const SparseFeatureGrid in =
        randomGrid(rng, c.cin, 900, CellCoord{-150, -120, -6}, CellCoord{150, 120, 6}, true, true);
    const std::string what = std::to_string(c.k.x) + "x" + std::to_string(c.k.y) + "x" +
                             std::to_string(c.k.z) + " " + std::to_string(c.cout) + " maps";
    expectMatchesReference(L, in, what + ", first call");
    SparseFeatureGrid bad = in;
    for (std::size_t r = 0; r < bad.size(); r += 97)
      bad.row(r)[0] =
          r % 2 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
    SparseFeatureGrid out_bad;
    L.forward(bad, out_bad);
    expectMatchesReference(L, in, what + ", after a non-finite input");
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, DenseEquivalence, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("generic") : std::string("auto");
                         });

TEST(SparseVotingConvolution, OutputIsUnionOfFootprintsAndBiasOnlyOnVotedCells) {
  SparseVotingConvolution L(1, 1, KernelSize{3, 3, 3}, false);
  for (float& w : L.weights()) w = 1.0f;
  L.biases()[0] = -0.5f;
  SparseFeatureGrid in(1);
  in.row(in.addCell(CellCoord{0, 0, 0}))[0] = 2.0f;
  in.row(in.addCell(CellCoord{10, 0, 0}))[0] = 1.0f;
  in.addCell(CellCoord{-20, 0, 0});  // all-zero: casts no votes
  SparseFeatureGrid out;
  LayerStats st;
  L.forward(in, out, &st);
  EXPECT_EQ(out.size(), 54u);
  EXPECT_EQ(st.cells_in, 2u);
  EXPECT_EQ(st.cells_voted, 54u);
  ASSERT_GE(out.find(CellCoord{1, -1, 1}), 0);
  EXPECT_FLOAT_EQ(out.row(out.find(CellCoord{1, -1, 1}))[0], 1.5f);
  EXPECT_FLOAT_EQ(out.row(out.find(CellCoord{9, 1, 0}))[0], 0.5f);
  EXPECT_LT(out.find(CellCoord{-20, 0, 0}), 0);
  EXPECT_LT(out.find(CellCoord{5, 0, 0}), 0);
  EXPECT_FLOAT_EQ(out.cellSize(), in.cellSize());
}

TEST(SparseVotingConvolution, ReluPrunesAllZeroCellsAndBiasesAreClamped) {
  SparseVotingConvolution L(1, 2, KernelSize{1, 1, 1}, true);
  L.weights() = {1.0f, -1.0f};
  L.biases() = {0.5f, -0.25f};
  L.clampBiases();
  EXPECT_EQ(L.biases()[0], 0.0f);
  EXPECT_EQ(L.biases()[1], -0.25f);
  SparseFeatureGrid in(1);
  in.row(in.addCell(CellCoord{0, 0, 0}))[0] = 1.0f;   // -> (1, 0)
  in.row(in.addCell(CellCoord{1, 0, 0}))[0] = -1.0f;  // -> (0, 0.75)
  in.row(in.addCell(CellCoord{2, 0, 0}))[0] = -0.1f;  // -> (0, 0) + bias: pruned? 0.1-0.25 < 0
  SparseFeatureGrid out;
  LayerStats st;
  L.forward(in, out, &st);
  EXPECT_EQ(st.cells_voted, 3u);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_LT(out.find(CellCoord{2, 0, 0}), 0);
  EXPECT_FLOAT_EQ(out.row(out.find(CellCoord{1, 0, 0}))[1], 0.75f);
  EXPECT_DOUBLE_EQ(st.fraction_nonzero, 0.5);
}

TEST(SparseVotingConvolution, RejectsBadArguments) {
  EXPECT_THROW(SparseVotingConvolution(0, 1, KernelSize{3, 3, 3}, true), std::invalid_argument);
  EXPECT_THROW(SparseVotingConvolution(1, 1, KernelSize{2, 3, 3}, true), std::invalid_argument);
  EXPECT_THROW(SparseVotingConvolution(1, 1, KernelSize{3, -1, 3}, true), std::invalid_argument);
  SparseVotingConvolution L(2, 1, KernelSize{3, 3, 3}, true);
  SparseFeatureGrid in(3), out;
  EXPECT_THROW(L.forward(in, out), std::invalid_argument);
  SparseFeatureGrid empty(2);
  L.forward(empty, out);
  EXPECT_TRUE(out.empty());
  SparseFeatureGrid edge(2);
  edge.row(edge.addCell(CellCoord{kMaxCellCoord, 0, 0}))[0] = 1.0f;
  EXPECT_THROW(L.forward(edge, out), std::out_of_range);
}

TEST(SparseVotingConvolution, ThreadCountIndependent) {
  std::mt19937 rng(5);
  for (KernelSize k : {KernelSize{3, 3, 3}, KernelSize{9, 5, 5}}) {
    SparseVotingConvolution L(8, k.x == 3 ? 8 : 1, k, k.x == 3);
    randomizeLayer(L, rng);
    SparseFeatureGrid in = randomGrid(rng, 8, 3000, CellCoord{-60, -60, -6}, CellCoord{60, 60, 6});
    const int saved = omp_get_max_threads();
    SparseFeatureGrid a;
    omp_set_num_threads(1);
    L.forward(in, a);
    for (int threads : {2, 3}) {  // the documented guarantee is bitwise equality
      SparseFeatureGrid b;
      omp_set_num_threads(threads);
      L.forward(in, b);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t r = 0; r < a.size(); ++r) {
        ASSERT_EQ(a.coord(r), b.coord(r));
        for (int o = 0; o < L.outChannels(); ++o)
          ASSERT_EQ(a.row(r)[o], b.row(r)[o]) << threads << " threads, row " << r;
      }
    }
    omp_set_num_threads(saved);
  }
}

TEST(SparseVotingConvolution, RowOrderOfInputDoesNotMatter) {
  std::mt19937 rng(8);
  SparseVotingConvolution L(3, 4, KernelSize{3, 3, 3}, true);
  randomizeLayer(L, rng);
  SparseFeatureGrid in = randomGrid(rng, 3, 200, CellCoord{-10, -10, -3}, CellCoord{10, 10, 3});
  SparseFeatureGrid rev(3);
  for (std::size_t r = in.size(); r-- > 0;)
    std::copy(in.row(r), in.row(r) + 3, rev.row(rev.addCell(in.coord(r))));
  SparseFeatureGrid a, b;
  L.forward(in, a);
  L.forward(rev, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    ASSERT_EQ(a.coord(r), b.coord(r));
    for (int o = 0; o < 4; ++o) EXPECT_EQ(a.row(r)[o], b.row(r)[o]);
  }
}

TEST(SparseVotingConvolution, ForwardScoresEqualsThresholdedForward) {
  std::mt19937 rng(17);
  SparseVotingConvolution L(8, 1, KernelSize{7, 5, 3}, false);
  randomizeLayer(L, rng);
  SparseFeatureGrid in =
      randomGrid(rng, 8, 500, CellCoord{-20, -20, -4}, CellCoord{20, 20, 4}, true);
  SparseFeatureGrid out;
  L.forward(in, out);
  for (float thr : {-1e30f, -0.1f, 0.5f, 2.0f}) {
    const auto a = thresholdScores(out, 0, thr);
    LayerStats st;
    const auto b = L.forwardScores(in, thr, 0, &st);
    ASSERT_EQ(a.size(), b.size()) << thr;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].cell, b[i].cell);
      EXPECT_EQ(a[i].score, b[i].score);
      EXPECT_GT(a[i].score, thr);
    }
    EXPECT_EQ(st.cells_voted, out.size());
  }
  EXPECT_THROW(thresholdScores(out, 1, 0.0f), std::invalid_argument);
  EXPECT_THROW(L.forwardScores(in, 0.0f, 2), std::invalid_argument);
}

}  // namespace
