// The score layer's coarse-to-fine search (ScoreSearch, SparseVotingConvolution::forwardScores):
// against the full search on clustered, detector-like inputs, for both kernels, strides 2 and 3
// and several margins -- every returned cell and score is bitwise one of the full search's, in
// its order; a cell of the full search is missing only where every lattice column (x = 0 mod
// stride, y = 0 mod stride_y; the y lattice votes through packed weights) within
// max(stride, stride_y) - 1 of it scores at most threshold - margin or has no voted cell (checked
// on the full score grid; with a margin above the scores' whole range, only cells with no voted
// lattice column near them can be missed); fewer cells are computed.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/score_threshold.h"

using namespace pcl_vote3deep;
using v3dtest::clusteredGrid;
using v3dtest::key;
using v3dtest::templateWeights;

namespace {

int floorMod(int a, int b) { return ((a % b) + b) % b; }

class ScoreSearchTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { SparseVotingConvolution::forceGenericKernel(GetParam()); }
  void TearDown() override { SparseVotingConvolution::forceGenericKernel(false); }
};

TEST_P(ScoreSearchTest, ReturnsTheFullSearchsCellsExceptWhereTheLatticeStaysLow) {
  const KernelSize kernels[] = {{23, 9, 9}, {7, 1, 7}, {5, 3, 3}};
  std::mt19937 rng(77);
  std::size_t missed_total = 0, fewer_computed = 0;
  for (const KernelSize& k : kernels)
    for (int rep = 0; rep < 2; ++rep) {
      SparseVotingConvolution L(8, 1, k, false);
      templateWeights(L, rng, -2.0f);
      const SparseFeatureGrid in = clusteredGrid(rng, 8, true);
      SparseFeatureGrid full;
      L.forward(in, full);
      std::vector<float> all;
      // Largest score per column (the lattice's test is on whole columns).
      std::map<std::pair<int, int>, float> column_max;
      for (std::size_t r = 0; r < full.size(); ++r) {
        const float v = full.row(r)[0];
        all.push_back(v);
        const CellCoord& c = full.coords()[r];
        auto [it, fresh] = column_max.try_emplace({c.x, c.y}, v);
        if (!fresh) it->second = std::max(it->second, v);
      }
      std::sort(all.begin(), all.end());
      ASSERT_GT(all.size(), 100u);
      const float range = all.back() - all.front();
      for (const float thr : {all[all.size() / 2], all[all.size() * 9 / 10], all[all.size() - 5]})
        for (const auto& [stride, stride_y] :
             {std::pair{2, 1}, std::pair{3, 1}, std::pair{2, 2}, std::pair{3, 2}, std::pair{1, 2}})
          for (const float margin : {0.0f, 0.3f * range / 10.0f, range + 1.0f}) {
            const int h = std::max(stride, stride_y) - 1;
            const std::string what = std::to_string(k.x) + "x" + std::to_string(k.y) + "x" +
                                     std::to_string(k.z) + " thr " + std::to_string(thr) +
                                     " stride " + std::to_string(stride) + "," +
                                     std::to_string(stride_y) + " margin " + std::to_string(margin);
            LayerStats exact_stats, coarse_stats;
            const auto exact = L.forwardScores(in, thr, 0, &exact_stats);
            const auto coarse =
                L.forwardScores(in, thr, 0, &coarse_stats, ScoreSearch{stride, margin, stride_y});
            // A subsequence of the exact list, bitwise.
            std::size_t j = 0;
            for (const ScoredCell& c : coarse) {
              while (j < exact.size() && exact[j].cell != c.cell) ++j;
              ASSERT_LT(j, exact.size()) << what << ": a cell the full search has not, or order";
              ASSERT_EQ(exact[j].score, c.score) << what;
              ++j;
            }
            // Every missed cell has only low lattice columns around it.
            std::map<std::tuple<int, int, int>, bool> kept;
            for (const ScoredCell& c : coarse) kept[key(c.cell)] = true;
            for (const ScoredCell& c : exact) {
              if (kept.count(key(c.cell))) continue;
              ++missed_total;
              for (int i = -h; i <= h; ++i)
                for (int jj = -h; jj <= h; ++jj) {
                  const int x = c.cell.x + i, y = c.cell.y + jj;
                  if (floorMod(x, stride) != 0 || floorMod(y, stride_y) != 0) continue;
                  const auto it = column_max.find({x, y});
                  if (it != column_max.end()) {
                    EXPECT_LE(it->second, thr - margin) << what << ": missed next to a candidate";
                  }
                }
            }
            EXPECT_EQ(coarse_stats.cells_voted, exact_stats.cells_voted) << what;
            EXPECT_EQ(coarse_stats.cells_out, coarse.size()) << what;
            if (margin == 0.0f)
              fewer_computed += coarse_stats.cells_scored < exact_stats.cells_scored;
          }
    }
  EXPECT_GT(missed_total, 0u);    // the cases reach the search's limit (the check is not vacuous)
  EXPECT_GT(fewer_computed, 0u);  // and it saves work
}

TEST(ScoreSearch, RefusesABadStrideOrMargin) {
  SparseVotingConvolution L(8, 1, KernelSize{3, 3, 3}, false);
  SparseFeatureGrid in(8, 0.2f);
  EXPECT_THROW(L.forwardScores(in, 0.0f, 0, nullptr, ScoreSearch{0, 0.0f}), std::invalid_argument);
  EXPECT_THROW(L.forwardScores(in, 0.0f, 0, nullptr, ScoreSearch{2, -1.0f}), std::invalid_argument);
  EXPECT_THROW(L.forwardScores(in, 0.0f, 0, nullptr, ScoreSearch{2, std::nanf("")}),
               std::invalid_argument);
  EXPECT_THROW(L.forwardScores(in, 0.0f, 0, nullptr, ScoreSearch{2, 1.0f, 0}),
               std::invalid_argument);
  EXPECT_TRUE(L.forwardScores(in, 0.0f, 0, nullptr, ScoreSearch{2, 0.5f}).empty());
  EXPECT_EQ(scoreSearchProblem(ScoreSearch{3, 1.0f, 2}), "");
  EXPECT_NE(scoreSearchProblem(ScoreSearch{3, 1.0f, 0}), "");
}

TEST(ScoreSearch, ParsesTheCommandLineSpelling) {
  const ScoreSearch a = parseScoreSearch("3,1,2");
  EXPECT_EQ(a.stride, 3);
  EXPECT_FLOAT_EQ(a.margin, 1.0f);
  EXPECT_EQ(a.stride_y, 2);
  const ScoreSearch b = parseScoreSearch("2,0.5");
  EXPECT_EQ(b.stride, 2);
  EXPECT_FLOAT_EQ(b.margin, 0.5f);
  EXPECT_EQ(b.stride_y, 1);
  for (const char* bad : {"3", "3,x", "0,1", "2.5,1", "3,-1", "3,1,2,4", "65,1", "3,1,0", "3,nan",
                          "3,1e", ""})
    EXPECT_THROW(parseScoreSearch(bad), std::invalid_argument) << bad;
}

INSTANTIATE_TEST_SUITE_P(Kernels, ScoreSearchTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("generic") : std::string("fastest");
                         });

}  // namespace
