// Network: Table I models, receptive fields, He init, forward paths, parameter access.
#include <gtest/gtest.h>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/network.h"

using namespace pcl_vote3deep;
using v3dtest::randomGrid;

namespace {

TEST(Network, ReceptiveFieldFromBox) {
  const ObjectBox car = defaultClassBox("Car");
  EXPECT_EQ(receptiveFieldForBox(car, 0.2f), (KernelSize{25, 11, 11}));
  EXPECT_EQ(receptiveFieldForBox(ObjectBox{1.0f, 1.0f, 1.0f}, 0.2f, 0.0f), (KernelSize{5, 5, 5}));
  EXPECT_EQ(receptiveFieldForBox(ObjectBox{1.0f, 1.0f, 1.0f}, 0.2f), (KernelSize{7, 7, 7}));
  EXPECT_EQ(receptiveFieldForBox(defaultClassBox("pedestrian"), 0.2f), (KernelSize{7, 7, 11}));
  EXPECT_THROW(defaultClassBox("Truck"), std::invalid_argument);
  EXPECT_THROW(receptiveFieldForBox(car, 0.0f), std::invalid_argument);
}

TEST(Network, PaperModelsAtoE) {
  const KernelSize rf{25, 11, 11};
  struct Expect {
    char m;
    std::vector<KernelSize> k;
  };
  const std::vector<Expect> ex = {{'A', {{25, 11, 11}}},
                                  {'B', {{3, 3, 3}, {23, 9, 9}}},
                                  {'C', {{5, 5, 5}, {21, 7, 7}}},
                                  {'D', {{3, 3, 3}, {3, 3, 3}, {21, 7, 7}}},
                                  {'E', {{5, 5, 5}, {3, 3, 3}, {19, 5, 5}}}};
  for (const auto& e : ex) {
    const ModelDescription d = paperModel(e.m, rf, 16);
    ASSERT_EQ(d.layers.size(), e.k.size()) << e.m;
    for (std::size_t i = 0; i < e.k.size(); ++i) EXPECT_EQ(d.layers[i].kernel, e.k[i]) << e.m;
    EXPECT_EQ(d.receptiveField(), rf);
    EXPECT_FALSE(d.layers.back().relu);
    EXPECT_EQ(d.layers.back().out_channels, 1);
    if (d.layers.size() > 1) {
      EXPECT_EQ(d.layers[0].out_channels, 16);
    }
    Network net(d);
    EXPECT_EQ(net.layer(0).inChannels(), 6);
    EXPECT_EQ(net.receptiveField(), rf);
  }
  EXPECT_THROW(paperModel('F', rf), std::invalid_argument);
  EXPECT_THROW(paperModel('E', KernelSize{5, 5, 5}), std::invalid_argument);
  EXPECT_THROW(paperModel('B', KernelSize{6, 5, 5}), std::invalid_argument);
}

TEST(Network, InvalidDescriptionsRejected) {
  ModelDescription d;
  EXPECT_THROW(Network{d}, std::invalid_argument);
  d.layers = {{KernelSize{3, 3, 3}, 1, true}};
  EXPECT_THROW(Network{d}, std::invalid_argument);  // ReLU on the score layer
  d.layers = {{KernelSize{3, 3, 3}, 2, false}};
  EXPECT_THROW(Network{d}, std::invalid_argument);  // 2 score channels
  d.layers = {{KernelSize{4, 3, 3}, 1, false}};
  EXPECT_THROW(Network{d}, std::invalid_argument);  // even kernel
  d.layers = {{KernelSize{3, 3, 3}, 1, false}};
  d.input_channels = 0;
  EXPECT_THROW(Network{d}, std::invalid_argument);
}

TEST(Network, HeInitialisationIsSeededAndScaled) {
  Network a(paperModel('D', KernelSize{11, 9, 9})), b(paperModel('D', KernelSize{11, 9, 9}));
  a.initializeHe(3);
  b.initializeHe(3);
  EXPECT_EQ(a.flatParameters(), b.flatParameters());
  b.initializeHe(4);
  EXPECT_NE(a.flatParameters(), b.flatParameters());
  for (std::size_t i = 0; i < a.numLayers(); ++i) {
    const auto& w = a.layer(i).weights();
    double s2 = 0;
    for (float v : w) s2 += v * v;
    const double var = s2 / w.size();
    const double expect = 2.0 / (a.layer(i).kernel().volume() * a.layer(i).inChannels());
    EXPECT_NEAR(var, expect, 0.25 * expect) << i;
    for (float v : a.layer(i).biases()) EXPECT_EQ(v, 0.0f);
  }
  EXPECT_EQ(a.parameterCount(), a.flatParameters().size());
}

TEST(Network, ParametersAndFlatAccessAgree) {
  Network net(paperModel('B', KernelSize{7, 5, 5}, 4));
  net.initializeHe(1);
  std::size_t total = 0;
  for (auto& p : net.parameters()) {
    total += p.size;
    if (p.is_bias) p.data[0] = 0.5f;
  }
  EXPECT_EQ(total, net.parameterCount());
  net.clampBiases();
  for (std::size_t i = 0; i < net.numLayers(); ++i) EXPECT_EQ(net.layer(i).biases()[0], 0.0f);
  std::vector<float> v = net.flatParameters();
  v[0] = 42.0f;
  net.setFlatParameters(v);
  EXPECT_EQ(net.layer(0).weights()[0], 42.0f);
  v.pop_back();
  EXPECT_THROW(net.setFlatParameters(v), std::invalid_argument);
}

TEST(Network, ForwardEqualsLayerChainAndScoresAndStats) {
  std::mt19937 rng(21);
  for (char m : {'A', 'B', 'C', 'D', 'E'}) {
    Network net(paperModel(m, KernelSize{13, 9, 9}));
    net.initializeHe(5);
    for (auto& p : net.parameters())
      if (p.is_bias)
        for (std::size_t i = 0; i < p.size; ++i) p.data[i] = -0.01f;
    SparseFeatureGrid in =
        randomGrid(rng, 6, 300, CellCoord{-30, -20, -4}, CellCoord{30, 20, 4}, true);
    std::vector<LayerStats> st;
    SparseFeatureGrid out = net.forward(in, &st);
    ASSERT_EQ(st.size(), net.numLayers());
    SparseFeatureGrid cur = in;
    for (std::size_t i = 0; i < net.numLayers(); ++i) {
      SparseFeatureGrid nxt;
      net.layer(i).forward(cur, nxt);
      EXPECT_EQ(st[i].cells_out, nxt.size());
      EXPECT_EQ(st[i].cells_in, i == 0 ? in.size() : cur.size());
      EXPECT_GT(st[i].multiply_adds, 0u);
      cur = std::move(nxt);
    }
    ASSERT_EQ(out.size(), cur.size());
    EXPECT_EQ(out.channels(), 1);
    for (std::size_t r = 0; r < out.size(); ++r) ASSERT_EQ(out.row(r)[0], cur.row(r)[0]);
    const auto sc = net.forwardScores(in, 0.1f, &st);
    const auto ref = thresholdScores(out, 0, 0.1f);
    ASSERT_EQ(sc.size(), ref.size()) << m;
    for (std::size_t i = 0; i < sc.size(); ++i) EXPECT_EQ(sc[i].score, ref[i].score);
    NetworkCache cache;
    const SparseFeatureGrid& o2 = net.forwardTrain(in, cache);
    ASSERT_EQ(o2.size(), out.size());
    EXPECT_EQ(cache.layers.size(), net.numLayers());
  }
}

}  // namespace
