// SharedFirstLayer and the layers' InputMaps: several networks' first layers run as one, each
// network's later layers reading its maps in place.  Against every network run alone, on
// clustered inputs, for both kernels, networks of two and three layers and first layers of 8, 6
// and 16 maps: the same scored cells and scores (bitwise, in order), the shared output's maps
// equal to each first layer's own output (cells outside it all zero there), the first layer's
// statistics as the network alone reports them; the shared layer and a layer reading maps in
// place against the plain dense convolution; the refusals.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/shared_first_layer.h"

using namespace pcl_vote3deep;
using v3dtest::clusteredGrid;
using v3dtest::denseReference;
using v3dtest::key;
using v3dtest::randomizeLayer;

namespace {

Network makeNetwork(std::mt19937& rng, int first_maps, std::vector<KernelSize> later,
                    KernelSize first = {3, 3, 3}, bool first_relu = true) {
  ModelDescription d;
  d.name = "test";
  d.input_channels = 6;
  d.layers.push_back(LayerDescription{first, first_maps, first_relu});
  for (std::size_t i = 0; i < later.size(); ++i) {
    const bool last = i + 1 == later.size();
    d.layers.push_back(LayerDescription{later[i], last ? 1 : 8, !last});
  }
  Network net(d);
  for (std::size_t l = 0; l < net.numLayers(); ++l)
    randomizeLayer(net.layer(l), rng, l == 0 ? 0.8f : 0.3f);
  return net;
}

class SharedFirstLayerTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { SparseVotingConvolution::forceGenericKernel(GetParam()); }
  void TearDown() override { SparseVotingConvolution::forceGenericKernel(false); }
};

TEST_P(SharedFirstLayerTest, EveryNetworkScoresAsAlone) {
  std::mt19937 rng(4242);
  for (int rep = 0; rep < 3; ++rep) {
    const Network a = makeNetwork(rng, 8, {{9, 5, 5}});
    const Network b = makeNetwork(rng, 6, {{3, 3, 3}, {3, 1, 7}});
    const Network c = makeNetwork(rng, 16, {{5, 3, 3}});
    const SharedFirstLayer shared({&a, &b, &c});
    ASSERT_EQ(shared.layer().outChannels(), 30);
    EXPECT_EQ(shared.maps(0).first, 0);
    EXPECT_EQ(shared.maps(1).first, 8);
    EXPECT_EQ(shared.maps(2).first, 14);
    const SparseFeatureGrid in = clusteredGrid(rng, 6, false);
    SparseFeatureGrid hidden;
    LayerStats shared_stats;
    shared.forward(in, hidden, &shared_stats);
    std::size_t scored_total = 0;
    for (std::size_t i = 0; i < shared.size(); ++i) {
      const Network& net = shared.network(i);
      // The shared output's maps are the network's own first-layer output.
      SparseFeatureGrid own;
      net.layer(0).forward(in, own);
      const int first = shared.maps(i).first, n = net.layer(0).outChannels();
      std::map<std::tuple<int, int, int>, std::size_t> own_row;
      for (std::size_t r = 0; r < own.size(); ++r) own_row[key(own.coords()[r])] = r;
      std::size_t matched = 0;
      for (std::size_t r = 0; r < hidden.size(); ++r) {
        auto it = own_row.find(key(hidden.coords()[r]));
        for (int o = 0; o < n; ++o) {
          const float v = hidden.row(r)[first + o];
          if (it == own_row.end())
            ASSERT_EQ(v, 0.0f) << "a cell outside network " << i << "'s output";
          else
            ASSERT_EQ(v, own.row(it->second)[o]) << "network " << i << ", map " << o;
        }
        matched += it != own_row.end();
      }
      ASSERT_EQ(matched, own.size());
      // Its later layers on its maps: the scores of the network alone.
      for (const float thr : {-0.5f, 0.0f, 1.0f}) {
        std::vector<LayerStats> alone_stats, after_stats;
        const std::vector<ScoredCell> alone = net.forwardScores(in, thr, &alone_stats);
        const std::vector<ScoredCell> after =
            net.forwardScoresAfterFirst(hidden, shared.maps(i), thr, &after_stats);
        ASSERT_EQ(alone.size(), after.size()) << "network " << i << ", threshold " << thr;
        for (std::size_t k = 0; k < alone.size(); ++k) {
          ASSERT_EQ(key(alone[k].cell), key(after[k].cell));
          ASSERT_EQ(alone[k].score, after[k].score);
        }
        scored_total += alone.size();
        ASSERT_EQ(after_stats.size(), net.numLayers());
        const LayerStats s0 = shared.layerStats(i, shared_stats, after_stats[1]);
        EXPECT_EQ(s0.cells_in, alone_stats[0].cells_in);
        EXPECT_EQ(s0.cells_voted, alone_stats[0].cells_voted);
        EXPECT_EQ(s0.cells_scored, alone_stats[0].cells_scored);
        EXPECT_EQ(s0.cells_out, alone_stats[0].cells_out);
        EXPECT_EQ(s0.multiply_adds, alone_stats[0].multiply_adds);
        EXPECT_EQ(s0.multiply_adds_nonzero, alone_stats[0].multiply_adds_nonzero);
        EXPECT_DOUBLE_EQ(s0.fraction_nonzero, alone_stats[0].fraction_nonzero);
        EXPECT_NEAR(s0.seconds, shared_stats.seconds * n / 30.0, 1e-12);
        for (std::size_t l = 1; l < net.numLayers(); ++l) {
          EXPECT_EQ(after_stats[l].cells_in, alone_stats[l].cells_in);
          EXPECT_EQ(after_stats[l].cells_out, alone_stats[l].cells_out);
          EXPECT_EQ(after_stats[l].multiply_adds_nonzero, alone_stats[l].multiply_adds_nonzero);
        }
      }
    }
    EXPECT_GT(scored_total, 0u);  // the comparison saw scores
  }
}

TEST_P(SharedFirstLayerTest, MatchesTheDenseReference) {
  // The shared layer against the plain dense convolution (eq. 1 over the bounding volume), and a
  // second layer reading one network's maps in place against the dense convolution of a grid of
  // those maps alone.
  std::mt19937 rng(99);
  const Network a = makeNetwork(rng, 8, {{7, 1, 7}});
  const Network b = makeNetwork(rng, 8, {{3, 3, 3}, {3, 1, 7}});
  const SharedFirstLayer shared({&a, &b});
  const SparseFeatureGrid in = clusteredGrid(rng, 6, false);
  SparseFeatureGrid hidden;
  shared.forward(in, hidden);
  const auto near = [](double ref, float v) {
    return std::abs(ref - v) <= 1e-5 * (1.0 + std::abs(ref));
  };
  const auto ref = denseReference(shared.layer(), in);
  ASSERT_EQ(ref.size(), hidden.size());
  for (std::size_t r = 0; r < hidden.size(); ++r) {
    auto it = ref.find(key(hidden.coords()[r]));
    ASSERT_NE(it, ref.end());
    for (int o = 0; o < 16; ++o) ASSERT_TRUE(near(it->second[o], hidden.row(r)[o])) << o;
  }
  SparseFeatureGrid maps_alone(8, in.cellSize());
  for (std::size_t r = 0; r < hidden.size(); ++r) {
    const std::size_t k = maps_alone.addCell(hidden.coords()[r]);
    for (int o = 0; o < 8; ++o) maps_alone.row(k)[o] = hidden.row(r)[8 + o];
  }
  SparseFeatureGrid second;
  b.layer(1).forward(hidden, shared.maps(1), second);
  const auto ref2 = denseReference(b.layer(1), maps_alone);
  ASSERT_GT(second.size(), 0u);
  ASSERT_EQ(ref2.size(), second.size());
  for (std::size_t r = 0; r < second.size(); ++r) {
    auto it = ref2.find(key(second.coords()[r]));
    ASSERT_NE(it, ref2.end());
    for (int o = 0; o < 8; ++o) ASSERT_TRUE(near(it->second[o], second.row(r)[o])) << o;
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, SharedFirstLayerTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "generic" : "simd"; });

TEST(SharedFirstLayer, CompatibleNeedsTwoLayersAndTheSameFirstShape) {
  std::mt19937 rng(5);
  const Network base = makeNetwork(rng, 8, {{7, 1, 7}});
  EXPECT_TRUE(SharedFirstLayer::compatible(base, makeNetwork(rng, 6, {{3, 3, 3}, {3, 1, 7}})));
  // 3 x 4 = 12 lanes: short votes, summed otherwise.
  EXPECT_FALSE(SharedFirstLayer::compatible(base, makeNetwork(rng, 4, {{3, 3, 3}, {3, 1, 7}})));
  EXPECT_FALSE(SharedFirstLayer::compatible(base, makeNetwork(rng, 8, {{7, 1, 7}}, {5, 5, 5})));
  EXPECT_FALSE(
      SharedFirstLayer::compatible(base, makeNetwork(rng, 8, {{7, 1, 7}}, {3, 3, 3}, false)));
  ModelDescription one;
  one.name = "one";
  one.input_channels = 6;
  one.layers.push_back(LayerDescription{{3, 3, 3}, 1, false});
  const Network single(one);
  EXPECT_FALSE(SharedFirstLayer::compatible(base, single));
  ModelDescription other_input = base.description();
  other_input.input_channels = 5;
  const Network five(other_input);
  EXPECT_FALSE(SharedFirstLayer::compatible(base, five));
  EXPECT_THROW(SharedFirstLayer({&base, &five}), std::invalid_argument);
  EXPECT_THROW(SharedFirstLayer(std::vector<const Network*>{}), std::invalid_argument);
  EXPECT_THROW(SharedFirstLayer({&base, nullptr}), std::invalid_argument);
  EXPECT_THROW(single.forwardScoresAfterFirst(SparseFeatureGrid(8, 0.2f), InputMaps{0}, 0.0f),
               std::logic_error);
}

TEST(SharedFirstLayer, InputMapsMustLieWithinTheGrid) {
  std::mt19937 rng(6);
  SparseVotingConvolution L(8, 1, {3, 3, 3}, false);
  randomizeLayer(L, rng);
  const SparseFeatureGrid in = clusteredGrid(rng, 12, false);
  SparseFeatureGrid out;
  EXPECT_NO_THROW(L.forward(in, InputMaps{4}, out));
  EXPECT_THROW(L.forward(in, InputMaps{5}, out), std::invalid_argument);
  EXPECT_THROW(L.forward(in, InputMaps{-1}, out), std::invalid_argument);
  EXPECT_THROW(L.forwardScores(in, InputMaps{5}, 0.0f), std::invalid_argument);
  // Without InputMaps the widths must match, as before.
  EXPECT_THROW(L.forward(in, out), std::invalid_argument);
}

}  // namespace
