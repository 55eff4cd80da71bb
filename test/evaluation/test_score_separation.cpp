// The scores of true and false detections (KittiEvaluator::scoreSamples, scoreSeparation)
// against cases whose truth is known by construction, and the quantile and AUC against brute
// force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "common/evaluation_test_support.h"
#include "pcl_vote3deep/evaluation/evaluation_report.h"
#include "pcl_vote3deep/evaluation/score_separation.h"

using namespace pcl_vote3deep;
using namespace pcl_vote3deep::test;

namespace {
KittiObject farCar() { return makeObject("Car", 900, 150, 1020, 250, 12.0f, 1.6f, 20.0f); }
}  // namespace

TEST(ScoreSeparation, TrueAndFalseDetectionsAndTheirAuc) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> score(-1.0f, 2.0f);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 25);
    std::vector<FrameLabels> gt = makeFrames(n), res = makeFrames(n);
    std::vector<double> hits, misses;
    for (int i = 0; i < n; ++i) {
      gt[i].objects.push_back(easyCar());
      if (rng() % 4 != 0) {
        const float s = score(rng);
        res[i].objects.push_back(withScore(easyCar(), s));
        hits.push_back(s);
        // A duplicate on the same car is a false detection: with every detection taken the
        // benchmark matches the first of equal overlaps, whatever their scores.
        if (rng() % 5 == 0) {
          const float d = score(rng);
          res[i].objects.push_back(withScore(easyCar(), d));
          misses.push_back(d);
        }
      }
      for (int k = static_cast<int>(rng() % 3); k > 0; --k) {
        const float s = score(rng);
        res[i].objects.push_back(withScore(farCar(), s));
        misses.push_back(s);
      }
    }
    const KittiScoreSamples samples = KittiEvaluator().scoreSamples(
        gt, res, KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kEasy);
    EXPECT_EQ(samples.n_gt, n);
    std::vector<double> t = samples.true_scores, f = samples.false_scores;
    std::sort(t.begin(), t.end());
    std::sort(f.begin(), f.end());
    std::sort(hits.begin(), hits.end());
    std::sort(misses.begin(), misses.end());
    ASSERT_EQ(t.size(), hits.size()) << "trial " << trial;
    ASSERT_EQ(f.size(), misses.size()) << "trial " << trial;
    for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], hits[i], 1e-6);
    for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(f[i], misses[i], 1e-6);

    const ScoreSeparation sep = scoreSeparation(samples);
    if (hits.empty() || misses.empty()) {
      EXPECT_TRUE(std::isnan(sep.auc));
      continue;
    }
    double pairs = 0.0;
    for (double h : hits)
      for (double m : misses) pairs += h > m ? 1.0 : (h == m ? 0.5 : 0.0);
    EXPECT_NEAR(sep.auc, pairs / (hits.size() * misses.size()), 1e-12) << "trial " << trial;
    for (std::size_t q = 0; q < kScoreQuantiles.size(); ++q) {
      // Nearest rank: the smallest value with at least q of the sample at or below it.
      auto reference = [&](const std::vector<double>& v) {
        for (double x : v)
          if (std::count_if(v.begin(), v.end(), [x](double y) { return y <= x; }) >=
              kScoreQuantiles[q] * v.size() - 1e-9)
            return x;
        return v.back();
      };
      EXPECT_NEAR(sep.true_quantiles[q], reference(hits), 1e-6);
      EXPECT_NEAR(sep.false_quantiles[q], reference(misses), 1e-6);
    }
  }
}

TEST(ScoreSeparation, ReportAndEdgeCases) {
  EXPECT_THROW(KittiEvaluator().scoreSamples({}, {}, KittiMetric::kAos, KittiClass::kCar,
                                             KittiDifficulty::kEasy),
               std::invalid_argument);

  std::vector<FrameLabels> gt = makeFrames(2), res = makeFrames(2);
  gt[0].objects.push_back(easyCar());
  res[0].objects = {withScore(easyCar(), 0.9f), withScore(farCar(), 0.2f)};
  const KittiEvaluator ev;
  const auto entries = kittiScoreSeparations(ev, gt, res, {KittiMetric::kImage, KittiMetric::kAos});
  ASSERT_EQ(entries.size(), 3u);  // AOS skipped; Car, Pedestrian, Cyclist
  EXPECT_EQ(entries[0].separation.n_true, 1u);
  EXPECT_EQ(entries[0].separation.n_false, 1u);
  EXPECT_DOUBLE_EQ(entries[0].separation.auc, 1.0);
  const std::string table = formatScoreSeparationTable(entries);
  EXPECT_NE(table.find("Car         |      1      1 | 0.90 0.90 0.90"), std::string::npos) << table;
  EXPECT_NE(table.find("Cyclist     |      0      0 | - - -"), std::string::npos) << table;
  const auto j = nlohmann::json::parse(kittiResultToJson(ev.evaluate(gt, res), 2, {}, entries));
  const auto& car = j["score_separation"]["image"]["car"]["moderate"];
  EXPECT_EQ(car["n_true"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(car["auc"].get<double>(), 1.0);
  EXPECT_TRUE(j["score_separation"]["image"]["cyclist"]["moderate"]["auc"].is_null());
}
