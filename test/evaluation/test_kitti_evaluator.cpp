// KittiEvaluator on hand-built cases whose AP follows by counting, for every metric.
//
// Most cases use 41 frames holding one easy car each: with n_gt >= 41 the benchmark's 41 score
// thresholds are one per object (recall k/41 for threshold k), so the 41 interpolated
// precisions are exactly the per-threshold precisions' running maxima.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/evaluation_test_support.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"

using namespace pcl_vote3deep;
using namespace pcl_vote3deep::test;

namespace {

constexpr KittiMetric kApMetrics[] = {KittiMetric::kImage, KittiMetric::kBev, KittiMetric::k3d,
                                      KittiMetric::kAos};

// 41 frames, each with one easy car and its exact detection (scores 0.50, 0.51, ...).
void perfectCars(std::vector<FrameLabels>& gt, std::vector<FrameLabels>& res, int n = 41) {
  gt = makeFrames(n);
  res = makeFrames(n);
  for (int i = 0; i < n; ++i) {
    gt[i].objects.push_back(easyCar());
    res[i].objects.push_back(withScore(easyCar(), 0.5f + 0.01f * i));
  }
}

// An object far from the standard car, in the image and on the ground.
KittiObject farCar() { return makeObject("Car", 900, 150, 1020, 250, 12.0f, 1.6f, 20.0f); }

}  // namespace

TEST(KittiScoreThresholds, RecallSteps) {
  // Fewer than 41 objects: every score is a threshold.
  std::vector<double> s20;
  for (int i = 0; i < 20; ++i) s20.push_back(i);
  const auto t20 = kittiScoreThresholds(s20, 20);
  ASSERT_EQ(t20.size(), 20u);
  EXPECT_EQ(t20.front(), 19.0);  // highest first
  EXPECT_EQ(t20.back(), 0.0);
  // Many objects: 41 thresholds, at recall nearest k/40.
  std::vector<double> s400;
  for (int i = 0; i < 400; ++i) s400.push_back(1000 - i);
  const auto t400 = kittiScoreThresholds(s400, 400);
  ASSERT_EQ(t400.size(), 41u);
  EXPECT_EQ(t400[0], 1000.0);      // recall 1/400, nearest 0
  EXPECT_EQ(t400[1], 1000.0 - 9);  // recall 10/400 = 1/40
  EXPECT_EQ(t400[40], 1000.0 - 399);
  // Only part of the objects found: thresholds stop at the last found one.
  std::vector<double> half(s400.begin(), s400.begin() + 200);
  const auto th = kittiScoreThresholds(half, 400);
  EXPECT_EQ(th.size(), 21u);
}

TEST(KittiAp, Interpolations) {
  std::vector<double> p(41, 0.0);
  for (int i = 0; i < 20; ++i) p[i] = 1.0;
  EXPECT_NEAR(kittiAp11(p), 5.0 / 11.0 * 100.0, 1e-12);   // 45.45
  EXPECT_NEAR(kittiAp40(p), 19.0 / 40.0 * 100.0, 1e-12);  // 47.5
  std::fill(p.begin(), p.end(), 1.0);
  EXPECT_NEAR(kittiAp11(p), 100.0, 1e-12);
  EXPECT_NEAR(kittiAp40(p), 100.0, 1e-12);
}

TEST(KittiEvaluator, OnePerfectDetection) {
  std::vector<FrameLabels> gt = makeFrames(1), res = makeFrames(1);
  gt[0].objects.push_back(easyCar());
  res[0].objects.push_back(withScore(easyCar(), 0.9f));
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    EXPECT_TRUE(r.valid);
    EXPECT_EQ(r.n_gt, 1);
    ASSERT_EQ(r.thresholds.size(), 1u);
    EXPECT_EQ(r.tp[0], 1);
    EXPECT_EQ(r.fp[0], 0);
    // One object fills only the first of the 41 samples (the benchmark's cap).
    EXPECT_NEAR(r.ap_11, 100.0 / 11.0, 1e-9) << kittiMetricKey(m);
    EXPECT_NEAR(r.ap_40, 0.0, 1e-12) << kittiMetricKey(m);
  }
  // With 41 objects the cap is gone.
  perfectCars(gt, res);
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kModerate);
    EXPECT_EQ(r.n_gt, 41);
    EXPECT_EQ(r.thresholds.size(), 41u);
    EXPECT_NEAR(r.ap_11, 100.0, 1e-9) << kittiMetricKey(m);
    EXPECT_NEAR(r.ap_40, 100.0, 1e-9) << kittiMetricKey(m);
  }
  // Other classes have neither ground truth nor detections: null.
  const auto all = ev.evaluate(gt, res);
  EXPECT_FALSE(all.get(KittiMetric::kImage, KittiClass::kCyclist, KittiDifficulty::kHard).valid);
  EXPECT_TRUE(all.get(KittiMetric::k3d, KittiClass::kCar, KittiDifficulty::kHard).valid);
}

TEST(KittiEvaluator, FalsePositiveRankedAboveTruePositives) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  res[0].objects.push_back(withScore(farCar(), 0.99f));  // a miss, scored above every hit
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    ASSERT_EQ(r.thresholds.size(), 41u);
    // Threshold k admits k+1 hits and the false positive: precision (k+1)/(k+2), increasing,
    // so every interpolated sample is the last one, 41/42.
    for (int k = 0; k < 41; ++k) {
      EXPECT_EQ(r.tp[k], k + 1);
      EXPECT_EQ(r.fp[k], 1);
      EXPECT_NEAR(r.precision[k], 41.0 / 42.0, 1e-12);
    }
    EXPECT_NEAR(r.ap_11, 100.0 * 41.0 / 42.0, 1e-9) << kittiMetricKey(m);
    EXPECT_NEAR(r.ap_40, 100.0 * 41.0 / 42.0, 1e-9) << kittiMetricKey(m);
  }
  // Ranked below every hit instead (0.1 < 0.50, the lowest threshold), it is never counted.
  res[0].objects.back().score = 0.1f;
  const KittiApResult low =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
  EXPECT_NEAR(low.ap_40, 100.0, 1e-9);
}

TEST(KittiEvaluator, DuplicateDetections) {
  // Frame i: the hit (score a_i = 0.50 + 0.01 i) and a slightly shifted duplicate (a_i - 0.005).
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  for (int i = 0; i < 41; ++i)
    res[i].objects.push_back(withScore(shifted(easyCar(), 3.0f, 0.05f), 0.495f + 0.01f * i));
  double expected11 = 0, expected40 = 0;
  for (int k = 0; k < 41; ++k) {
    // Threshold k (the (k+1)-th best hit) admits k+1 hits and k duplicates, decreasing in k.
    const double p = (k + 1.0) / (2.0 * k + 1.0);
    if (k % 4 == 0) expected11 += p / 11.0 * 100.0;
    if (k >= 1) expected40 += p / 40.0 * 100.0;
  }
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    ASSERT_EQ(r.thresholds.size(), 41u);
    for (int k = 0; k < 41; ++k) {
      EXPECT_EQ(r.tp[k], k + 1) << kittiMetricKey(m);
      EXPECT_EQ(r.fp[k], k) << kittiMetricKey(m);
    }
    EXPECT_NEAR(r.ap_11, expected11, 1e-9) << kittiMetricKey(m);
    EXPECT_NEAR(r.ap_40, expected40, 1e-9) << kittiMetricKey(m);
  }
}

TEST(KittiEvaluator, DetectionInsideDontCare) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  // A DontCare region (no 3D box) and a top-scored car detection mostly inside it.
  KittiObject dc =
      makeObject("DontCare", 880, 140, 1040, 260, -1000, -1000, -1000, -1, -1, -1, -10);
  gt[0].objects.push_back(dc);
  res[0].objects.push_back(withScore(farCar(), 0.99f));
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    if (m == KittiMetric::kImage || m == KittiMetric::kAos) {
      // Image plane: the detection lies in the DontCare area, so it is no false positive.
      EXPECT_EQ(r.fp[0], 0) << kittiMetricKey(m);
      EXPECT_NEAR(r.ap_40, 100.0, 1e-9) << kittiMetricKey(m);
    } else {
      // BEV / 3D: DontCare regions have no 3D extent; the detection is a false positive.
      EXPECT_EQ(r.fp[0], 1) << kittiMetricKey(m);
      EXPECT_NEAR(r.ap_40, 100.0 * 41.0 / 42.0, 1e-9) << kittiMetricKey(m);
    }
  }
  // The DontCare test is intersection over the detection's area, > 0.7 for Car: a detection
  // with 60 % of its area inside still counts as a false positive.
  gt[0].objects.back().bbox = Eigen::Vector4f(900 + 48, 150, 1100, 250);  // 72 of 120 px
  const KittiApResult r =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
  EXPECT_EQ(r.fp[0], 1);
  EXPECT_NEAR(r.ap_40, 100.0 * 41.0 / 42.0, 1e-9);
}

TEST(KittiEvaluator, NeutralClasses) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  // A Van in the ground truth, found by a top-scored Car detection: neither hit nor miss.
  KittiObject van = farCar();
  van.type = "Van";
  gt[0].objects.push_back(van);
  res[0].objects.push_back(withScore(farCar(), 0.99f));
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    EXPECT_EQ(r.n_gt, 41) << kittiMetricKey(m);
    EXPECT_EQ(r.fp[0], 0) << kittiMetricKey(m);
    EXPECT_NEAR(r.ap_40, 100.0, 1e-9) << kittiMetricKey(m);
  }
  // A Truck is not neutral for Car: the same detection is a false positive.
  gt[0].objects.back().type = "Truck";
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    EXPECT_NEAR(r.ap_40, 100.0 * 41.0 / 42.0, 1e-9) << kittiMetricKey(m);
  }

  // Person_sitting is neutral for Pedestrian; Cyclist has no neutral class.
  std::vector<FrameLabels> pg = makeFrames(41), pr = makeFrames(41);
  auto ped = [](float u, float x) {
    return makeObject("Pedestrian", u, 150, u + 40, 250, x, 1.7f, 15.0f, 1.8f, 0.6f, 0.8f);
  };
  for (int i = 0; i < 41; ++i) {
    pg[i].objects.push_back(ped(300, -3));
    pr[i].objects.push_back(withScore(ped(300, -3), 0.5f + 0.01f * i));
  }
  KittiObject sitting = ped(700, 3);
  sitting.type = "Person_sitting";
  pg[0].objects.push_back(sitting);
  pr[0].objects.push_back(withScore(ped(700, 3), 0.99f));
  for (KittiMetric m : kApMetrics) {
    const KittiApResult r = ev.evaluate(pg, pr, m, KittiClass::kPedestrian, KittiDifficulty::kEasy);
    EXPECT_EQ(r.n_gt, 41);
    EXPECT_NEAR(r.ap_40, 100.0, 1e-9) << kittiMetricKey(m);
  }
}

TEST(KittiEvaluator, IgnoredGroundTruth) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  // Frame 0 gets a partly occluded car (occlusion 1: moderate and hard only) that nobody
  // detects, and frame 1 one of 30 px height (not easy), detected with the top score.
  KittiObject occluded = farCar();
  occluded.occlusion = 1;
  gt[0].objects.push_back(occluded);
  KittiObject small = makeObject("Car", 900, 150, 960, 180, 12.0f, 1.6f, 40.0f);
  gt[1].objects.push_back(small);
  res[1].objects.push_back(withScore(small, 0.99f));
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics) {
    // Easy: both ignored -- the miss is no false negative, the small hit no false positive.
    const KittiApResult e = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
    EXPECT_EQ(e.n_gt, 41) << kittiMetricKey(m);
    EXPECT_EQ(e.fn.back(), 0) << kittiMetricKey(m);
    EXPECT_NEAR(e.ap_40, 100.0, 1e-9) << kittiMetricKey(m);
    // Moderate: both count; 42 of 43 objects found, no false positive.  The benchmark's
    // threshold sampling keeps 40 of the 42 hit scores (recall (i+1)/43 falls behind the step
    // i/40 after i = 20, so two scores are skipped), all with precision 1: 40 filled samples.
    const KittiApResult mo = ev.evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kModerate);
    EXPECT_EQ(mo.n_gt, 43) << kittiMetricKey(m);
    for (int fp : mo.fp) EXPECT_EQ(fp, 0);
    EXPECT_NEAR(mo.recall.back(), 42.0 / 43.0, 1e-12);
    EXPECT_EQ(mo.fn.back(), 1);
    // Precision 1 at every threshold: AP counts the filled samples.
    const int filled = static_cast<int>(mo.thresholds.size());
    EXPECT_EQ(filled, 40);
    EXPECT_NEAR(mo.ap_40, 100.0 * (filled - 1) / 40.0, 1e-9);
    EXPECT_NEAR(mo.ap_11, 100.0 * 10.0 / 11.0, 1e-9);
  }
}

TEST(KittiEvaluator, DetectionsUnderMinimumHeightAreIgnored) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  // A 24.9 px high car detection matching nothing: under 25 px (the benchmark truncates it to
  // 24) it is ignored, not a false positive, at every difficulty.
  res[0].objects.push_back(
      withScore(makeObject("Car", 900, 150, 960, 174.9f, 12, 1.6f, 45), 0.99f));
  KittiEvaluator ev;
  for (KittiMetric m : kApMetrics)
    for (KittiDifficulty d : kKittiDifficulties) {
      const KittiApResult r = ev.evaluate(gt, res, m, KittiClass::kCar, d);
      EXPECT_NEAR(r.ap_40, 100.0, 1e-9) << kittiMetricKey(m);
    }
  // 39.9 px: ignored for easy (truncated to 39 < 40), a false positive for moderate.
  res[0].objects.back().bbox[3] = 189.9f;
  const KittiApResult e =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
  const KittiApResult mo =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kModerate);
  EXPECT_NEAR(e.ap_40, 100.0, 1e-9);
  EXPECT_NEAR(mo.ap_40, 100.0 * 41.0 / 42.0, 1e-9);
}

TEST(KittiEvaluator, GroundTruthHeightAndTruncationLimits) {
  // Exactly 40 px is not easy (height must exceed the minimum); truncation 0.15 is easy, 0.16
  // not; decimals are compared as the file's text (0.15 is not float(0.15) > 0.15).
  std::vector<FrameLabels> gt = makeFrames(3), res = makeFrames(3);
  gt[0].objects.push_back(makeObject("Car", 500, 181.78f, 620, 221.78f, 0, 1.6f, 20));
  KittiObject t15 = easyCar();
  t15.truncation = 0.15f;
  gt[1].objects.push_back(t15);
  KittiObject t16 = easyCar();
  t16.truncation = 0.16f;
  gt[2].objects.push_back(t16);
  KittiEvaluator ev;
  const KittiApResult e =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
  EXPECT_EQ(e.n_gt, 1);
  const KittiApResult mo =
      ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kModerate);
  EXPECT_EQ(mo.n_gt, 3);
  EXPECT_TRUE(mo.valid);  // ground truth without detections: AP 0, not null
  EXPECT_EQ(mo.ap_11, 0.0);
}

TEST(KittiEvaluator, OrientationSimilarity) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  for (auto& f : res) f.objects[0].alpha += static_cast<float>(M_PI / 2);  // similarity 0.5
  KittiEvaluator ev;
  const auto all = ev.evaluate(gt, res);
  const auto& aos = all.get(KittiMetric::kAos, KittiClass::kCar, KittiDifficulty::kEasy);
  const auto& ap = all.get(KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
  EXPECT_NEAR(ap.ap_40, 100.0, 1e-9);
  EXPECT_NEAR(aos.ap_40, 50.0, 1e-5);
  EXPECT_NEAR(aos.ap_11, 50.0, 1e-5);
  // A detection without orientation (alpha -10) disables AOS, as in the benchmark.
  res[3].objects[0].alpha = -10.0f;
  const auto none = ev.evaluate(gt, res);
  EXPECT_FALSE(none.get(KittiMetric::kAos, KittiClass::kCar, KittiDifficulty::kEasy).valid);
  EXPECT_TRUE(none.get(KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy).valid);
}

TEST(KittiEvaluator, LooseOverlapAndMetricSelection) {
  std::vector<FrameLabels> gt, res;
  perfectCars(gt, res);
  // Shift every detection 0.8 m sideways (BEV IoU (4-0.8... ) along x: the car is 4 m long
  // along x, so BEV IoU = 3.2 / 4.8 = 0.667: under 0.7, over 0.5.
  for (auto& f : res) f.objects[0].location.x() += 0.8f;
  KittiEvaluator::Options opt;
  opt.image = false;
  opt.box3d = false;
  KittiEvaluator strict(opt);
  const auto rs = strict.evaluate(gt, res);
  EXPECT_FALSE(rs.hasMetric(KittiMetric::kImage));
  EXPECT_FALSE(rs.hasMetric(KittiMetric::kAos));
  EXPECT_TRUE(rs.hasMetric(KittiMetric::kBev));
  EXPECT_NEAR(rs.get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kEasy).ap_40, 0.0,
              1e-12);
  opt.loose_overlap = true;
  KittiEvaluator loose(opt);
  EXPECT_NEAR(loose.evaluate(gt, res)
                  .get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kEasy)
                  .ap_40,
              100.0, 1e-9);
}

TEST(KittiEvaluator, RejectsMisalignedFrames) {
  std::vector<FrameLabels> gt = makeFrames(2), res = makeFrames(3);
  KittiEvaluator ev;
  EXPECT_THROW(ev.evaluate(gt, res), std::invalid_argument);
  res = makeFrames(2);
  res[1].id = "other";
  EXPECT_THROW(ev.evaluate(gt, res), std::invalid_argument);
}

// Recall-sampled AP (KittiApResult::ap_11_recall / ap_40_recall) against a brute-force PR curve:
// n < 40 frames with one easy car each, a hit for a random subset of them and random misses,
// random scores.  Below 40 objects every hit's score is a threshold, so the evaluator's curve is
// the whole PR curve and the recall-sampled AP must equal the straightforward computation.
TEST(KittiEvaluator, RecallSampledApMatchesBruteForce) {
  std::mt19937 rng(7);
  KittiEvaluator ev;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 39);
    std::vector<FrameLabels> gt = makeFrames(n), res = makeFrames(n);
    std::vector<std::pair<float, bool>> dets;  // score, hit
    std::uniform_real_distribution<float> score(0.0f, 1.0f);
    for (int i = 0; i < n; ++i) {
      gt[i].objects.push_back(easyCar());
      if (rng() % 4 != 0) {
        const float s = score(rng);
        res[i].objects.push_back(withScore(easyCar(), s));
        dets.push_back({s, true});
      }
      if (rng() % 3 == 0) {
        const float s = score(rng);
        res[i].objects.push_back(withScore(farCar(), s));
        dets.push_back({s, false});
      }
    }
    std::sort(dets.begin(), dets.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<double> rec, prec;
    int tp = 0;
    for (std::size_t k = 0; k < dets.size(); ++k) {
      tp += dets[k].second;
      rec.push_back(static_cast<double>(tp) / n);
      prec.push_back(static_cast<double>(tp) / static_cast<double>(k + 1));
    }
    auto reference = [&](int points) {
      const int first = points == 11 ? 0 : 1, last = points == 11 ? 10 : 40;
      double sum = 0.0;
      for (int i = first; i <= last; ++i) {
        double best = 0.0;
        for (std::size_t k = 0; k < rec.size(); ++k)
          if (rec[k] >= static_cast<double>(i) / last - 1e-12) best = std::max(best, prec[k]);
        sum += best;
      }
      return 100.0 * sum / points;
    };
    const KittiApResult r =
        ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
    EXPECT_NEAR(r.ap_11_recall, reference(11), 1e-9) << "trial " << trial << ", n " << n;
    EXPECT_NEAR(r.ap_40_recall, reference(40), 1e-9) << "trial " << trial << ", n " << n;
  }
}

// Precision at 50 % and 80 % recall (KittiApResult::precision_at_recall_50 / _80) against a
// brute-force sweep: for every detection score as threshold, count the hits and misses above it
// (one easy car per frame, hits on it, misses far away, so the matching is unambiguous), and take
// the best precision among the thresholds reaching the recall; 0 where none does.
TEST(KittiEvaluator, PrecisionAtRecallMatchesBruteForce) {
  std::mt19937 rng(11);
  int reached80 = 0, missed80 = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 30);
    std::vector<FrameLabels> gt = makeFrames(n), res = makeFrames(n);
    std::vector<std::pair<float, bool>> dets;  // score, hit
    std::uniform_real_distribution<float> score(-1.0f, 1.0f);
    for (int i = 0; i < n; ++i) {
      gt[i].objects.push_back(easyCar());
      if (rng() % 5 != 0) {
        const float s = score(rng);
        res[i].objects.push_back(withScore(easyCar(), s));
        dets.push_back({s, true});
      }
      for (int k = static_cast<int>(rng() % 3); k > 0; --k) {
        const float s = score(rng);
        res[i].objects.push_back(withScore(farCar(), s));
        dets.push_back({s, false});
      }
    }
    auto reference = [&](double r) {
      double best = 0.0;
      for (const auto& [t, unused] : dets) {
        int tp = 0, fp = 0;
        for (const auto& [s, hit] : dets)
          if (s >= t) (hit ? tp : fp) += 1;
        if (static_cast<double>(tp) / n >= r - 1e-12)
          best = std::max(best, 100.0 * tp / static_cast<double>(tp + fp));
      }
      return best;
    };
    for (KittiMetric m : {KittiMetric::kImage, KittiMetric::kBev, KittiMetric::k3d}) {
      const KittiApResult r =
          KittiEvaluator().evaluate(gt, res, m, KittiClass::kCar, KittiDifficulty::kEasy);
      EXPECT_NEAR(r.precision_at_recall_50, reference(0.5), 1e-9) << "trial " << trial;
      EXPECT_NEAR(r.precision_at_recall_80, reference(0.8), 1e-9) << "trial " << trial;
    }
    (reference(0.8) > 0.0 ? reached80 : missed80) += 1;
  }
  // Both branches (recall reached, never reached) are exercised.
  EXPECT_GT(reached80, 0);
  EXPECT_GT(missed80, 0);
}

TEST(KittiEvaluator, PrecisionAtRecallOfSmallCases) {
  // 4 cars; scores: hit 0.9, miss 0.8, hit 0.7, hit 0.6, miss 0.5 (4th car never found).
  std::vector<FrameLabels> gt = makeFrames(4), res = makeFrames(4);
  for (int i = 0; i < 4; ++i) gt[i].objects.push_back(easyCar());
  res[0].objects = {withScore(easyCar(), 0.9f), withScore(farCar(), 0.8f)};
  res[1].objects = {withScore(easyCar(), 0.7f)};
  res[2].objects = {withScore(easyCar(), 0.6f), withScore(farCar(), 0.5f)};
  const KittiApResult r = KittiEvaluator().evaluate(gt, res, KittiMetric::kBev, KittiClass::kCar,
                                                    KittiDifficulty::kEasy);
  // Recall 1/2 at 0.7 (2 of 3 true), 3/4 at 0.6 (3 of 4): the better of the two.
  EXPECT_NEAR(r.precision_at_recall_50, 75.0, 1e-9);
  EXPECT_NEAR(r.precision_at_recall_80, 0.0, 1e-12);  // recall stops at 3/4
  EXPECT_NEAR(precisionAtRecall({0.25, 0.5, 0.75}, {1.0, 0.5, 0.75}, 0.5), 0.75, 1e-12);
  EXPECT_NEAR(precisionAtRecall({}, {}, 0.5), 0.0, 1e-12);
}

TEST(KittiEvaluator, RecallSampledApHasNoSmallSetCap) {
  std::vector<FrameLabels> gt, res;
  for (int n : {1, 7, 12}) {
    perfectCars(gt, res, n);
    KittiEvaluator ev;
    const KittiApResult r =
        ev.evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kEasy);
    // The benchmark's sampling: ceil(n / 4) of 11 samples and n - 1 of 40 for a perfect result.
    EXPECT_NEAR(r.ap_11, 100.0 * ((n + 3) / 4) / 11.0, 1e-9) << n;
    EXPECT_NEAR(r.ap_40, 100.0 * (n - 1) / 40.0, 1e-9) << n;
    EXPECT_NEAR(r.ap_11_recall, 100.0, 1e-9) << n;
    EXPECT_NEAR(r.ap_40_recall, 100.0, 1e-9) << n;
  }
  // From 41 objects on, both samplings agree.
  perfectCars(gt, res, 41);
  res[0].objects.push_back(withScore(farCar(), 0.99f));
  const KittiApResult r = KittiEvaluator().evaluate(gt, res, KittiMetric::kImage, KittiClass::kCar,
                                                    KittiDifficulty::kEasy);
  EXPECT_NEAR(r.ap_11_recall, r.ap_11, 1e-9);
  EXPECT_NEAR(r.ap_40_recall, r.ap_40, 1e-9);
}

TEST(KittiEvaluatorOptions, SelectMetricsByName) {
  pcl_vote3deep::KittiEvaluator::Options o;
  o.selectMetrics("bev");
  EXPECT_TRUE(o.bev);
  EXPECT_FALSE(o.image || o.orientation || o.box3d);
  o.selectMetrics("image");
  EXPECT_TRUE(o.image && o.orientation);
  EXPECT_FALSE(o.bev || o.box3d);
  o.selectMetrics("all");
  EXPECT_TRUE(o.image && o.orientation && o.bev && o.box3d);
  o.selectMetrics("3d");
  EXPECT_TRUE(o.box3d);
  EXPECT_FALSE(o.image || o.bev);
  EXPECT_THROW(o.selectMetrics("BEV"), std::invalid_argument);
}
