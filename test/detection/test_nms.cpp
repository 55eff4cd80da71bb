// Non-maximum suppression: invariants against a brute-force check on random detections.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "pcl_vote3deep/detection/non_maximum_suppression.h"
#include "pcl_vote3deep/detection/score_local_maxima.h"

using namespace pcl_vote3deep;

namespace {
std::vector<Detection> randomDetections(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> pos(-6.0f, 6.0f), yaw(-3.2f, 3.2f), score(-1.0f, 3.0f);
  std::vector<Detection> out(n);
  for (Detection& d : out) {
    d.class_name = rng() % 3 == 0 ? "Pedestrian" : "Car";
    const bool car = d.class_name == "Car";
    d.box =
        OrientedBox::fromCenter(Eigen::Vector3f(pos(rng), pos(rng), 0.1f * pos(rng)),
                                car ? 4.0f : 0.8f, car ? 1.8f : 0.8f, car ? 1.6f : 1.8f, yaw(rng));
    d.score = score(rng);
    d.orientation_bin = static_cast<int>(rng() % 4);
  }
  return out;
}
}  // namespace

TEST(NonMaximumSuppression, GreedyInvariantsHold) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const auto dets = randomDetections(rng, 120);
    for (NmsOverlap kind : {NmsOverlap::k3d, NmsOverlap::kBev}) {
      const double thr = 0.2;
      auto overlap = [&](const Detection& a, const Detection& b) {
        return kind == NmsOverlap::k3d ? overlap3d(a.box, b.box) : bevOverlap(a.box, b.box);
      };
      const auto kept = nonMaximumSuppression(dets, thr, kind);
      // Sorted by score; no two kept detections of a class overlap by more than thr.
      for (std::size_t i = 1; i < kept.size(); ++i) EXPECT_GE(kept[i - 1].score, kept[i].score);
      for (std::size_t i = 0; i < kept.size(); ++i)
        for (std::size_t j = i + 1; j < kept.size(); ++j) {
          if (kept[i].class_name == kept[j].class_name) {
            EXPECT_LE(overlap(kept[i], kept[j]), thr);
          }
        }
      // Every dropped detection overlaps a kept one of its class with at least its score.
      for (const Detection& d : dets) {
        const bool is_kept = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
          return k.score == d.score && k.box.bottom_center == d.box.bottom_center;
        });
        if (is_kept) continue;
        const bool explained = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
          return k.class_name == d.class_name && k.score >= d.score && overlap(k, d) > thr;
        });
        EXPECT_TRUE(explained);
      }
      // The result does not depend on the input order.
      auto shuffled = dets;
      std::shuffle(shuffled.begin(), shuffled.end(), rng);
      const auto again = nonMaximumSuppression(shuffled, thr, kind);
      ASSERT_EQ(again.size(), kept.size());
      for (std::size_t i = 0; i < kept.size(); ++i)
        EXPECT_EQ(again[i].box.bottom_center, kept[i].box.bottom_center);
    }
  }
}

TEST(NonMaximumSuppression, LimitsAndNonFiniteScores) {
  std::mt19937 rng(2);
  auto dets = randomDetections(rng, 50);
  dets[3].score = NAN;
  const auto kept = nonMaximumSuppression(dets, 1.0, NmsOverlap::k3d, 5);  // nothing suppressed
  int cars = 0, peds = 0;
  for (const Detection& d : kept) {
    EXPECT_TRUE(std::isfinite(d.score));
    (d.class_name == "Car" ? cars : peds)++;
  }
  EXPECT_EQ(cars, 5);
  EXPECT_EQ(peds, 5);
  EXPECT_TRUE(nonMaximumSuppression({}, 0.5).empty());
}

TEST(ScoreLocalMaxima, MatchesBruteForceOnRandomCells) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> coord(-6, 6), q(0, 5);
  for (int trial = 0; trial < 30; ++trial) {
    std::map<std::tuple<int, int, int>, float> unique;
    for (int i = 0; i < 400; ++i)
      unique[{coord(rng), coord(rng), coord(rng) / 2}] = static_cast<float>(q(rng));  // ties
    std::vector<ScoredCell> cells;
    for (const auto& [k, s] : unique)
      cells.push_back(ScoredCell{CellCoord{std::get<0>(k), std::get<1>(k), std::get<2>(k)}, s});
    std::shuffle(cells.begin(), cells.end(), rng);
    const auto kept = scoreLocalMaxima(cells);
    // Reference: O(n^2) over all pairs.
    std::vector<ScoredCell> ref;
    for (const ScoredCell& c : cells) {
      bool beaten = false;
      for (const ScoredCell& o : cells) {
        if (o.cell == c.cell) continue;
        if (std::abs(o.cell.x - c.cell.x) > 1 || std::abs(o.cell.y - c.cell.y) > 1 ||
            std::abs(o.cell.z - c.cell.z) > 1)
          continue;
        if (o.score > c.score ||
            (o.score == c.score && packCellCoord(o.cell) < packCellCoord(c.cell)))
          beaten = true;
      }
      if (!beaten) ref.push_back(c);
    }
    ASSERT_EQ(kept.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_EQ(kept[i].cell, ref[i].cell);
      EXPECT_EQ(kept[i].score, ref[i].score);
    }
    EXPECT_FALSE(kept.empty());
  }
  EXPECT_TRUE(scoreLocalMaxima({}).empty());
}
