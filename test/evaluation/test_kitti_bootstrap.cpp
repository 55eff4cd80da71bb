// KittiEvaluator::bootstrap against a reference that copies every resample's frames and
// evaluates them from scratch, and on sets whose spread follows by construction.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/evaluation_test_support.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

using namespace pcl_vote3deep;
using namespace pcl_vote3deep::test;

namespace {

// Frames with 0-3 cars each, every car found (at a random score), missed, or found off target,
// plus false positives: the AP depends on which frames a resample draws.
void randomFrames(std::mt19937& rng, int n, std::vector<FrameLabels>& gt,
                  std::vector<FrameLabels>& res) {
  gt = makeFrames(n);
  res = makeFrames(n);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int f = 0; f < n; ++f) {
    const int cars = static_cast<int>(rng() % 4);
    for (int c = 0; c < cars; ++c) {
      const float col = 100.0f + 250.0f * c, x = -8.0f + 5.0f * c;
      gt[f].objects.push_back(easyCar(col, x));
      const float r = u(rng);
      if (r < 0.6f)
        res[f].objects.push_back(withScore(easyCar(col, x), u(rng)));
      else if (r < 0.8f)
        res[f].objects.push_back(withScore(shifted(easyCar(col, x), 70.0f, 2.0f), u(rng)));
    }
    if (u(rng) < 0.5f) res[f].objects.push_back(withScore(easyCar(1000.0f, 12.0f), u(rng)));
  }
}

// The straightforward bootstrap: copy the drawn frames, evaluate them, take the percentiles.
std::vector<double> referenceAps(const KittiEvaluator& ev, const std::vector<FrameLabels>& gt,
                                 const std::vector<FrameLabels>& res, KittiMetric metric,
                                 const KittiBootstrapOptions& o) {
  std::vector<double> aps;
  const std::size_t n = gt.size();
  for (int b = 0; b < o.resamples; ++b) {
    std::mt19937_64 rng(o.seed + static_cast<std::uint64_t>(b));
    std::vector<FrameLabels> g, r;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t f = static_cast<std::size_t>(rng() % n);
      g.push_back(gt[f]);
      r.push_back(res[f]);
    }
    const KittiApResult a = ev.evaluate(g, r, metric, KittiClass::kCar, KittiDifficulty::kEasy);
    if (a.valid) aps.push_back(a.ap_11);
  }
  return aps;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

}  // namespace

TEST(KittiBootstrap, MatchesCopiedResamplesOnRandomSets) {
  std::mt19937 rng(5);
  const KittiEvaluator ev;
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<FrameLabels> gt, res;
    randomFrames(rng, 12 + 7 * trial, gt, res);
    KittiBootstrapOptions o;
    o.resamples = 40;
    o.seed = 100 + trial;
    o.confidence = 0.8;
    for (KittiMetric m : {KittiMetric::kImage, KittiMetric::kBev, KittiMetric::kAos}) {
      const KittiApBootstrap b =
          ev.bootstrap(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy, o);
      const std::vector<double> ref = referenceAps(ev, gt, res, m, o);
      ASSERT_EQ(b.valid, static_cast<int>(ref.size()));
      EXPECT_EQ(b.resamples, 40);
      EXPECT_NEAR(b.ap_11.lower, percentile(ref, 0.1), 1e-9) << trial;
      EXPECT_NEAR(b.ap_11.upper, percentile(ref, 0.9), 1e-9) << trial;
      double mean = 0, ss = 0;
      for (double a : ref) mean += a / ref.size();
      for (double a : ref) ss += (a - mean) * (a - mean);
      EXPECT_NEAR(b.ap_11.std_error, std::sqrt(ss / (ref.size() - 1)), 1e-9);
      EXPECT_LE(b.ap_11.lower, b.ap_11.upper);
      EXPECT_GT(b.ap_11.upper - b.ap_11.lower, 0.0) << "a random set should spread";
    }
  }
}

TEST(KittiBootstrap, IdenticalFramesGiveAPointInterval) {
  // Every frame the same: every resample is the set itself.
  std::vector<FrameLabels> gt = makeFrames(50), res = makeFrames(50);
  for (int i = 0; i < 50; ++i) {
    gt[i].objects = {easyCar(), easyCar(900.0f, 10.0f)};
    res[i].objects = {withScore(easyCar(), 0.9f), withScore(easyCar(600.0f, 30.0f), 0.5f)};
  }
  const KittiEvaluator ev;
  const KittiApResult point =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
  KittiBootstrapOptions o;
  o.resamples = 25;
  const KittiApBootstrap b =
      ev.bootstrap(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o);
  EXPECT_EQ(b.valid, 25);
  EXPECT_DOUBLE_EQ(b.ap_11.lower, point.ap_11);
  EXPECT_DOUBLE_EQ(b.ap_11.upper, point.ap_11);
  EXPECT_DOUBLE_EQ(b.ap_40_recall.upper, point.ap_40_recall);
  EXPECT_NEAR(b.ap_11.std_error, 0.0, 1e-12);
}

TEST(KittiBootstrap, SpreadShrinksWithTheSetSize) {
  // The same mix of frames, 4x as many: the AP's spread over resamples halves (1 / sqrt(n)).
  std::mt19937 rng(9);
  std::vector<FrameLabels> gt, res;
  randomFrames(rng, 40, gt, res);
  std::vector<FrameLabels> gt4, res4;
  for (int k = 0; k < 4; ++k) {
    gt4.insert(gt4.end(), gt.begin(), gt.end());
    res4.insert(res4.end(), res.begin(), res.end());
  }
  const KittiEvaluator ev;
  KittiBootstrapOptions o;
  o.resamples = 300;
  const double s1 =
      ev.bootstrap(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o)
          .ap_40.std_error;
  const double s4 =
      ev.bootstrap(gt4, res4, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o)
          .ap_40.std_error;
  EXPECT_GT(s1, 1.0);
  EXPECT_NEAR(s4 / s1, 0.5, 0.15);
}

TEST(KittiBootstrap, CountsResamplesWithoutTheClassAndRejectsBadSettings) {
  // One frame of 20 holds the only cyclist: resamples that miss it have no cyclist AP.
  std::vector<FrameLabels> gt = makeFrames(20), res = makeFrames(20);
  gt[3].objects.push_back(
      makeObject("Cyclist", 500, 150, 560, 250, 0.0f, 1.6f, 15.0f, 1.7f, 0.6f, 1.8f));
  const KittiEvaluator ev;
  KittiBootstrapOptions o;
  o.resamples = 200;
  const KittiApBootstrap b =
      ev.bootstrap(gt, res, KittiMetric::kImage, KittiClass::kCyclist, KittiDifficulty::kEasy, o);
  // P(frame 3 never drawn) = (19/20)^20 = 0.358.
  EXPECT_NEAR(b.valid / 200.0, 1.0 - std::pow(19.0 / 20.0, 20.0), 0.1);
  o.resamples = 0;
  EXPECT_THROW(
      ev.bootstrap(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o),
      std::invalid_argument);
  o.resamples = 10;
  o.confidence = 1.0;
  EXPECT_THROW(
      ev.bootstrap(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o),
      std::invalid_argument);
  o.confidence = 0.9;
  EXPECT_THROW(
      ev.bootstrap({}, {}, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o),
      std::invalid_argument);
  std::vector<FrameLabels> shorter(res.begin(), res.end() - 1);
  EXPECT_THROW(
      ev.bootstrap(gt, shorter, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o),
      std::invalid_argument);
}

TEST(KittiBootstrap, PairedComparisonMatchesCopiedResamples) {
  std::mt19937 rng(21);
  const KittiEvaluator ev;
  std::vector<FrameLabels> gt, a;
  randomFrames(rng, 30, gt, a);
  // b: a with every frame's first detection dropped in a third of the frames.
  std::vector<FrameLabels> b = a;
  for (std::size_t f = 0; f < b.size(); f += 3)
    if (!b[f].objects.empty()) b[f].objects.erase(b[f].objects.begin());
  KittiBootstrapOptions o;
  o.resamples = 60;
  o.seed = 3;
  const KittiApComparison c =
      ev.compare(gt, a, b, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy, o);
  EXPECT_DOUBLE_EQ(
      c.a.ap_11,
      ev.evaluate(gt, a, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy).ap_11);
  EXPECT_DOUBLE_EQ(
      c.b.ap_11,
      ev.evaluate(gt, b, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy).ap_11);
  // Reference: copy each resample's frames for both result sets.
  std::vector<double> diffs;
  int a_better = 0;
  for (int r = 0; r < o.resamples; ++r) {
    std::mt19937_64 g(o.seed + static_cast<std::uint64_t>(r));
    std::vector<FrameLabels> gr, ar, br;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      const std::size_t f = static_cast<std::size_t>(g() % gt.size());
      gr.push_back(gt[f]);
      ar.push_back(a[f]);
      br.push_back(b[f]);
    }
    const KittiApResult ra =
        ev.evaluate(gr, ar, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
    const KittiApResult rb =
        ev.evaluate(gr, br, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
    if (!ra.valid || !rb.valid) continue;
    diffs.push_back(ra.ap_11 - rb.ap_11);
    a_better += ra.ap_11 > rb.ap_11;
  }
  ASSERT_EQ(c.difference.valid, static_cast<int>(diffs.size()));
  EXPECT_NEAR(c.difference.ap_11.lower, percentile(diffs, 0.05), 1e-9);
  EXPECT_NEAR(c.difference.ap_11.upper, percentile(diffs, 0.95), 1e-9);
  EXPECT_NEAR(c.share_a_better, a_better / static_cast<double>(diffs.size()), 1e-12);
  EXPECT_GT(c.difference.ap_11.upper, c.difference.ap_11.lower);
}

TEST(KittiBootstrap, ComparisonWithItselfIsZeroAndChecksFrames) {
  std::mt19937 rng(4);
  std::vector<FrameLabels> gt, a;
  randomFrames(rng, 20, gt, a);
  const KittiEvaluator ev;
  KittiBootstrapOptions o;
  o.resamples = 30;
  const KittiApComparison c =
      ev.compare(gt, a, a, KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kEasy, o);
  EXPECT_EQ(c.difference.ap_11.lower, 0.0);
  EXPECT_EQ(c.difference.ap_11.upper, 0.0);
  EXPECT_EQ(c.share_a_better, 0.0);
  EXPECT_EQ(c.share_b_better, 0.0);
  std::vector<FrameLabels> shorter(a.begin(), a.end() - 1);
  EXPECT_THROW(
      ev.compare(gt, a, shorter, KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kEasy, o),
      std::invalid_argument);
}

TEST(KittiBootstrap, SameIntervalsOnOneAndTwoThreads) {
  std::mt19937 rng(8);
  std::vector<FrameLabels> gt, res;
  randomFrames(rng, 25, gt, res);
  KittiEvaluator::Options opt;
  opt.bootstrap.resamples = 64;
  const KittiEvaluator ev(opt);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const KittiEvaluationResult one = ev.evaluate(gt, res);
  omp_set_num_threads(2);
  const KittiEvaluationResult two = ev.evaluate(gt, res);
  omp_set_num_threads(saved);
  for (KittiMetric m :
       {KittiMetric::kImage, KittiMetric::kAos, KittiMetric::kBev, KittiMetric::k3d})
    for (KittiDifficulty d : kKittiDifficulties) {
      const KittiApBootstrap& a = one.get(m, KittiClass::kCar, d).bootstrap;
      const KittiApBootstrap& b = two.get(m, KittiClass::kCar, d).bootstrap;
      EXPECT_EQ(a.resamples, 64);
      EXPECT_EQ(a.valid, b.valid);
      EXPECT_EQ(a.ap_11.lower, b.ap_11.lower);
      EXPECT_EQ(a.ap_40.upper, b.ap_40.upper);
      EXPECT_EQ(a.ap_11_recall.std_error, b.ap_11_recall.std_error);
    }
  // Without Options::bootstrap the results carry none.
  EXPECT_EQ(KittiEvaluator()
                .evaluate(gt, res)
                .get(KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy)
                .bootstrap.resamples,
            0);
}

TEST(KittiBootstrap, AllMetricsComparisonEqualsTheSingleCalls) {
  std::mt19937 rng(17);
  std::vector<FrameLabels> gt, a;
  randomFrames(rng, 24, gt, a);
  std::vector<FrameLabels> b = a;
  for (std::size_t f = 1; f < b.size(); f += 2)
    if (!b[f].objects.empty()) b[f].objects.pop_back();
  KittiBootstrapOptions o;
  o.resamples = 40;
  o.seed = 9;
  for (const bool bev_only : {false, true}) {
    KittiEvaluator::Options opt;
    if (bev_only) opt.image = opt.box3d = opt.orientation = false;
    const KittiEvaluator ev(opt);
    const std::vector<KittiComparisonEntry> all = ev.compare(gt, a, b, o);
    // evaluate()'s metrics, in its order, each with every class and difficulty.
    const std::vector<KittiMetric> metrics = ev.evaluate(gt, a).metrics();
    ASSERT_EQ(all.size(), metrics.size() * kKittiClasses.size() * kKittiDifficulties.size());
    std::size_t k = 0;
    for (KittiMetric m : metrics)
      for (KittiClass cls : kKittiClasses)
        for (KittiDifficulty d : kKittiDifficulties) {
          const KittiComparisonEntry& e = all[k++];
          ASSERT_EQ(e.metric, m);
          ASSERT_EQ(e.cls, cls);
          ASSERT_EQ(e.difficulty, d);
          const KittiApComparison one = ev.compare(gt, a, b, m, cls, d, o);
          EXPECT_EQ(e.comparison.a.valid, one.a.valid);
          EXPECT_DOUBLE_EQ(e.comparison.a.ap_11, one.a.ap_11);
          EXPECT_DOUBLE_EQ(e.comparison.b.ap_40, one.b.ap_40);
          EXPECT_EQ(e.comparison.difference.valid, one.difference.valid);
          EXPECT_DOUBLE_EQ(e.comparison.difference.ap_11.lower, one.difference.ap_11.lower);
          EXPECT_DOUBLE_EQ(e.comparison.difference.ap_40_recall.upper,
                           one.difference.ap_40_recall.upper);
          EXPECT_DOUBLE_EQ(e.comparison.share_a_better, one.share_a_better);
        }
    if (!bev_only) {
      // The cars differ between a and b, so the comparison is not trivially zero.
      const KittiApComparison& car = all[1].comparison;  // image, Car, moderate
      EXPECT_GT(car.difference.valid, 0);
      EXPECT_GT(car.difference.ap_11.upper - car.difference.ap_11.lower, 0.0);
    }
  }
  std::vector<FrameLabels> shorter(b.begin(), b.end() - 1);
  EXPECT_THROW(KittiEvaluator().compare(gt, a, shorter, o), std::invalid_argument);
  KittiBootstrapOptions bad = o;
  bad.resamples = 0;
  EXPECT_THROW(KittiEvaluator().compare(gt, a, b, bad), std::invalid_argument);
}
