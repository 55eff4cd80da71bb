// The evaluator on the real KITTI frames in data/kitti_sample: ground truth against itself
// (the benchmark's maximum, capped by the 41-threshold sampling), the frames replicated 10
// times (cap removed), and jittered copies of the ground truth (AP falls, never rises).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/evaluation/label_frames.h"

using namespace pcl_vote3deep;

namespace {

const std::string kLabelDir = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample/label_2";

std::vector<FrameLabels> sampleFrames() {
  return loadLabelFrames(kLabelDir, listLabelIds(kLabelDir), MissingLabelFile::kError);
}

std::vector<FrameLabels> replicate(const std::vector<FrameLabels>& frames, int times) {
  std::vector<FrameLabels> out;
  for (int r = 0; r < times; ++r)
    for (const auto& f : frames) {
      FrameLabels c = f;
      c.id = f.id + "_" + std::to_string(r);
      out.push_back(c);
    }
  return out;
}

// What a perfect detector scores on n objects (n <= 40): the benchmark keeps one threshold per
// object, so only samples 0 .. n-1 of the 41 have precision 1.
double perfectAp11(int n) { return n == 0 ? 0.0 : 100.0 * ((n - 1) / 4 + 1) / 11.0; }
double perfectAp40(int n) { return n == 0 ? 0.0 : 100.0 * (n - 1) / 40.0; }

constexpr KittiMetric kAll[] = {KittiMetric::kImage, KittiMetric::kBev, KittiMetric::k3d,
                                KittiMetric::kAos};

}  // namespace

TEST(KittiSampleEvaluation, GroundTruthCounts) {
  // Counted by hand from the label files (height > 40/25/25 px, occlusion <= 0/1/2,
  // truncation <= 0.15/0.30/0.50; all sample objects have truncation 0):
  //   Car easy: 000003, 002155 (x 0.34, x -10.83)                                   -> 3
  //   Car moderate: + 000002, 000004 (first), 002155 (x 4.93, -10.56), 007347 (x 13.72) -> 8
  //   Car hard: + 002155 occlusion 2 (x 4.38, -10.75, -10.07, -14.84)                -> 12
  //   Pedestrian: 000000 and 000005 (easy, moderate), + 007347 (occlusion 2, 25.44 px) -> 2/2/3
  //   Cyclist: 000001 has occlusion 3 and 007347 is 23 px high                       -> 0/0/0
  const auto gt = sampleFrames();
  ASSERT_EQ(gt.size(), 8u);
  KittiEvaluator ev;
  const auto r = ev.evaluate(gt, gt);
  const int expected[3][3] = {{3, 8, 12}, {2, 2, 3}, {0, 0, 0}};
  for (KittiMetric m : kAll)
    for (KittiClass c : kKittiClasses)
      for (KittiDifficulty d : kKittiDifficulties)
        EXPECT_EQ(r.get(m, c, d).n_gt, expected[static_cast<int>(c)][static_cast<int>(d)])
            << kittiMetricKey(m) << " " << kittiClassKey(c) << " " << kittiDifficultyKey(d);
}

TEST(KittiSampleEvaluation, GroundTruthAgainstItselfGivesTheCappedMaximum) {
  const auto gt = sampleFrames();
  KittiEvaluator ev;
  const auto r = ev.evaluate(gt, gt);
  for (KittiMetric m : kAll)
    for (KittiClass c : kKittiClasses)
      for (KittiDifficulty d : kKittiDifficulties) {
        const KittiApResult& a = r.get(m, c, d);
        // Every class has detections (the labels themselves), so none is null.
        EXPECT_TRUE(a.valid);
        EXPECT_NEAR(a.ap_11, perfectAp11(a.n_gt), 1e-9)
            << kittiMetricKey(m) << " " << kittiClassKey(c) << " " << kittiDifficultyKey(d);
        EXPECT_NEAR(a.ap_40, perfectAp40(a.n_gt), 1e-9)
            << kittiMetricKey(m) << " " << kittiClassKey(c) << " " << kittiDifficultyKey(d);
        for (int fp : a.fp) EXPECT_EQ(fp, 0);
      }
  // The figures, spelled out: Car 9.09 / 18.18 / 27.27 (11-point), 5.00 / 17.50 / 27.50
  // (40-point); Pedestrian 9.09 / 9.09 / 9.09 and 2.50 / 2.50 / 5.00; Cyclist 0 (no countable
  // ground truth).
  const auto& car = r.get(KittiMetric::kImage, KittiClass::kCar, KittiDifficulty::kModerate);
  EXPECT_NEAR(car.ap_11, 200.0 / 11.0, 1e-9);
  EXPECT_NEAR(car.ap_40, 17.5, 1e-9);
  const auto& ped = r.get(KittiMetric::k3d, KittiClass::kPedestrian, KittiDifficulty::kHard);
  EXPECT_NEAR(ped.ap_11, 100.0 / 11.0, 1e-9);
  EXPECT_NEAR(ped.ap_40, 5.0, 1e-9);
}

TEST(KittiSampleEvaluation, ReplicatedTenTimesRemovesTheCap) {
  const auto gt = replicate(sampleFrames(), 10);
  KittiEvaluator ev;
  const auto r = ev.evaluate(gt, gt);
  // 10x counts: Car 30 / 80 / 120, Pedestrian 20 / 20 / 30.  From 41 objects on the cap is
  // gone (100); 20 objects give the example, 45.45 (11-point) and 47.5 (40-point).
  struct Expect {
    KittiClass c;
    KittiDifficulty d;
    int n;
    double ap11, ap40;
  };
  const Expect cases[] = {
      {KittiClass::kCar, KittiDifficulty::kEasy, 30, 800.0 / 11.0, 72.5},
      {KittiClass::kCar, KittiDifficulty::kModerate, 80, 100.0, 100.0},
      {KittiClass::kCar, KittiDifficulty::kHard, 120, 100.0, 100.0},
      {KittiClass::kPedestrian, KittiDifficulty::kEasy, 20, 500.0 / 11.0, 47.5},
      {KittiClass::kPedestrian, KittiDifficulty::kModerate, 20, 500.0 / 11.0, 47.5},
      {KittiClass::kPedestrian, KittiDifficulty::kHard, 30, 800.0 / 11.0, 72.5},
  };
  for (KittiMetric m : kAll)
    for (const Expect& e : cases) {
      const KittiApResult& a = r.get(m, e.c, e.d);
      EXPECT_EQ(a.n_gt, e.n);
      EXPECT_NEAR(a.ap_11, e.ap11, 1e-9) << kittiMetricKey(m) << " " << kittiClassKey(e.c);
      EXPECT_NEAR(a.ap_40, e.ap40, 1e-9) << kittiMetricKey(m) << " " << kittiClassKey(e.c);
    }
}

TEST(KittiSampleEvaluation, JitteredGroundTruthLosesPrecisionMonotonically) {
  const auto gt = replicate(sampleFrames(), 10);
  // One set of random draws (fixed seed), scaled by the jitter level: every box moves along
  // the same direction further at each level.  Scores are random and level-independent.
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.05, 1.0);
  struct Draw {
    double du, dv, dx, dy, dz, dry, score;
  };
  std::vector<std::vector<Draw>> draws(gt.size());
  for (std::size_t f = 0; f < gt.size(); ++f)
    for (std::size_t i = 0; i < gt[f].objects.size(); ++i)
      draws[f].push_back({n01(rng), n01(rng), n01(rng), n01(rng), n01(rng), n01(rng), u01(rng)});

  const double levels[] = {0.0, 0.02, 0.05, 0.1, 0.2, 0.4};
  KittiEvaluator ev;
  std::vector<KittiEvaluationResult> results;
  for (double s : levels) {
    std::vector<FrameLabels> res = gt;
    for (std::size_t f = 0; f < res.size(); ++f)
      for (std::size_t i = 0; i < res[f].objects.size(); ++i) {
        KittiObject& o = res[f].objects[i];
        const Draw& d = draws[f][i];
        const float w = o.bbox[2] - o.bbox[0], h = o.bbox[3] - o.bbox[1];
        o.bbox[0] += static_cast<float>(s * d.du * w);
        o.bbox[2] += static_cast<float>(s * d.du * w);
        o.bbox[1] += static_cast<float>(s * d.dv * h);
        o.bbox[3] += static_cast<float>(s * d.dv * h);
        o.location.x() += static_cast<float>(s * d.dx * o.length);
        o.location.y() += static_cast<float>(s * d.dy * o.height);
        o.location.z() += static_cast<float>(s * d.dz * o.length);
        o.rotation_y += static_cast<float>(s * d.dry);
        o.alpha += static_cast<float>(s * d.dry);
        o.score = static_cast<float>(d.score);
        o.has_score = true;
      }
    results.push_back(ev.evaluate(gt, res));
  }
  // The figures, for the record (--gtest_output=xml): moderate AP_40 per level.
  for (KittiMetric m : kAll)
    for (KittiClass c : {KittiClass::kCar, KittiClass::kPedestrian}) {
      std::string fig;
      for (const auto& r : results) {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%s%.2f", fig.empty() ? "" : " ",
                      r.get(m, c, KittiDifficulty::kModerate).ap_40);
        fig += buf;
      }
      RecordProperty(kittiMetricKey(m) + "_" + kittiClassKey(c) + "_moderate_ap40", fig);
    }
  for (KittiMetric m : kAll)
    for (KittiClass c : {KittiClass::kCar, KittiClass::kPedestrian})
      for (KittiDifficulty d : kKittiDifficulties) {
        for (std::size_t k = 1; k < results.size(); ++k) {
          const auto& prev = results[k - 1].get(m, c, d);
          const auto& cur = results[k].get(m, c, d);
          EXPECT_LE(cur.ap_11, prev.ap_11 + 1e-9)
              << kittiMetricKey(m) << " " << kittiClassKey(c) << " " << kittiDifficultyKey(d)
              << " level " << levels[k];
          EXPECT_LE(cur.ap_40, prev.ap_40 + 1e-9)
              << kittiMetricKey(m) << " " << kittiClassKey(c) << " " << kittiDifficultyKey(d)
              << " level " << levels[k];
        }
        // Unjittered: the maximum; heavily jittered: far below it.
        EXPECT_NEAR(results.front().get(m, c, d).ap_40,
                    c == KittiClass::kCar && d != KittiDifficulty::kEasy ? 100.0
                    : d == KittiDifficulty::kHard                        ? 72.5
                    : c == KittiClass::kCar                              ? 72.5
                                                                         : 47.5,
                    1e-9);
        EXPECT_LT(results.back().get(m, c, d).ap_40, 0.5 * results.front().get(m, c, d).ap_40);
      }
}
