// Range bins (range_bins.h) against a brute-force reference: on random small frames the AP of
// each bin, evaluated by KittiEvaluator on the bin's objects, equals a direct count over score
// thresholds of that bin's ground truth and detections; and the Waymo convention at a bin edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/evaluation_test_support.h"
#include "pcl_vote3deep/evaluation/evaluation_report.h"
#include "pcl_vote3deep/evaluation/range_bins.h"

using namespace pcl_vote3deep;
using namespace pcl_vote3deep::test;

namespace {

// A car with a square 1.8 m footprint (so the footprint is the same for any heading
// convention), bottom centre at lateral x and depth z, a 60 px image box (every difficulty).
KittiObject squareCar(double x, double z) {
  return makeObject("Car", 100.0f, 100.0f, 160.0f, 160.0f, static_cast<float>(x), 1.6f,
                    static_cast<float>(z), 1.5f, 1.8f, 1.8f, 0.0f);
}

double brute(const KittiObject& o) {
  return std::hypot(o.location.x() - kKittiLidarOriginX, o.location.z() - kKittiLidarOriginZ);
}

// Bird's-eye IoU of two axis-aligned squares, by hand.
double squareIou(const KittiObject& a, const KittiObject& b) {
  const double s = 1.8;
  const double ix = std::max(0.0, s - std::fabs(a.location.x() - b.location.x()));
  const double iz = std::max(0.0, s - std::fabs(a.location.z() - b.location.z()));
  const double inter = ix * iz;
  return inter / (2.0 * s * s - inter);
}

// The reference AP_11 at actual recall levels of one bin for cars, every ground truth counted:
// at threshold t a car is found when a detection of score >= t overlaps it by more than 0.7;
// every other detection of score >= t is false.  Valid only where no detection overlaps two
// cars by more than 0.7 (the frames below keep cars 8 m apart).  Returns -1 for a bin with
// neither ground truth nor detections.
double referenceAp(const std::vector<FrameLabels>& gt, const std::vector<FrameLabels>& res,
                   const KittiRangeBin& bin, int* n_gt_out) {
  std::vector<double> scores;
  int n_gt = 0;
  for (std::size_t f = 0; f < gt.size(); ++f) {
    for (const auto& g : gt[f].objects) n_gt += bin.contains(brute(g));
    for (const auto& d : res[f].objects)
      if (bin.contains(brute(d))) scores.push_back(d.score);
  }
  *n_gt_out = n_gt;
  if (n_gt == 0 && scores.empty()) return -1.0;
  std::vector<std::pair<double, double>> pr;  // recall, precision per threshold
  for (double t : scores) {
    int found = 0, above = 0;
    for (std::size_t f = 0; f < gt.size(); ++f) {
      for (const auto& d : res[f].objects) above += bin.contains(brute(d)) && d.score >= t;
      for (const auto& g : gt[f].objects) {
        if (!bin.contains(brute(g))) continue;
        bool hit = false;
        for (const auto& d : res[f].objects)
          hit = hit || (bin.contains(brute(d)) && d.score >= t && squareIou(d, g) > 0.7);
        found += hit;
      }
    }
    pr.emplace_back(n_gt > 0 ? found / static_cast<double>(n_gt) : 0.0,
                    found / static_cast<double>(above));
  }
  double sum = 0.0;
  for (int i = 0; i <= 10; ++i) {
    double best = 0.0;
    for (const auto& [r, p] : pr)
      if (r >= i / 10.0 - 1e-12) best = std::max(best, p);
    sum += best;
  }
  return sum / 11.0 * 100.0;
}

// Random frames: up to 5 cars per frame in lanes 8 m apart at 3-65 m depth, each detected with
// probability 0.7 (jittered by up to 0.5 m: IoU above or below 0.7), sometimes twice, plus
// false detections between the lanes.  Scores are distinct.
void randomFrames(std::uint32_t seed, std::vector<FrameLabels>& gt, std::vector<FrameLabels>& res) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nf = 6;
  gt = makeFrames(nf);
  res = makeFrames(nf);
  int k = 0;
  auto score = [&k, &u, &rng] { return static_cast<float>(u(rng) + 2.0 * k++); };
  for (int f = 0; f < nf; ++f)
    for (int lane = 0; lane < 5; ++lane) {
      const double x = -16.0 + 8.0 * lane;
      if (u(rng) < 0.8) {
        const double z = 3.0 + 62.0 * u(rng);
        gt[f].objects.push_back(squareCar(x, z));
        for (int copy = 0; copy < 2; ++copy)
          if (u(rng) < (copy == 0 ? 0.7 : 0.2))
            res[f].objects.push_back(
                withScore(squareCar(x + 0.5 * (2.0 * u(rng) - 1.0), z + 0.5 * (2.0 * u(rng) - 1.0)),
                          score()));
      }
      if (u(rng) < 0.3)
        res[f].objects.push_back(withScore(squareCar(x + 4.0, 3.0 + 62.0 * u(rng)), score()));
    }
  // Shuffle the scores so that rank does not follow the drawing order.
  std::vector<float> all;
  for (const auto& fr : res)
    for (const auto& d : fr.objects) all.push_back(d.score);
  std::shuffle(all.begin(), all.end(), rng);
  std::size_t i = 0;
  for (auto& fr : res)
    for (auto& d : fr.objects) d.score = all[i++];
}

KittiEvaluator bevEvaluator() {
  KittiEvaluator::Options o;
  o.image = o.orientation = o.box3d = false;
  return KittiEvaluator(o);
}

}  // namespace

TEST(RangeBins, RangeIsGroundPlaneDistanceFromTheLidar) {
  // 3 m to the side, 4 m ahead of the LiDAR (which sits 0.27 m behind the camera).
  EXPECT_NEAR(kittiObjectRange(squareCar(3.0, 4.0 + kKittiLidarOriginZ)), 5.0, 1e-6);
  KittiObject high = squareCar(3.0, 4.0 + kKittiLidarOriginZ);
  high.location.y() = -7.0f;  // height plays no part
  EXPECT_NEAR(kittiObjectRange(high), 5.0, 1e-6);
  const auto bins = kittiDefaultRangeBins();
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0].key(), "0-20");
  EXPECT_EQ(bins[1].key(), "20-40");
  EXPECT_EQ(bins[2].key(), "40+");
  EXPECT_TRUE(bins[1].contains(20.0));  // half-open
  EXPECT_FALSE(bins[0].contains(20.0));
  EXPECT_TRUE(bins[2].contains(1e6));
}

TEST(RangeBins, EachBinMatchesBruteForceReference) {
  const KittiEvaluator ev = bevEvaluator();
  int bins_checked = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    std::vector<FrameLabels> gt, res;
    randomFrames(seed, gt, res);
    const auto ranges = evaluateByRange(ev, gt, res, kittiDefaultRangeBins());
    ASSERT_EQ(ranges.size(), 3u);
    int total_gt = 0;
    for (const auto& range : ranges) {
      int n_gt = 0;
      const double ref = referenceAp(gt, res, range.bin, &n_gt);
      for (KittiDifficulty d : kKittiDifficulties) {
        const KittiApResult& r = range.result.get(KittiMetric::kBev, KittiClass::kCar, d);
        EXPECT_EQ(r.n_gt, n_gt) << "seed " << seed << " bin " << range.bin.key();
        EXPECT_EQ(r.valid, ref >= 0.0) << "seed " << seed << " bin " << range.bin.key();
        if (ref >= 0.0) {
          EXPECT_NEAR(r.ap_11_recall, ref, 1e-9) << "seed " << seed << " bin " << range.bin.key();
        }
      }
      total_gt += n_gt;
      bins_checked += ref > 0.0 && ref < 100.0;  // a bin with both hits and errors
    }
    // The bins split the whole evaluation's ground truth.
    EXPECT_EQ(
        total_gt,
        ev.evaluate(gt, res).get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kHard).n_gt);
  }
  EXPECT_GE(bins_checked, 12);  // the cases are not trivial
}

TEST(RangeBins, OneBinOverEverythingIsTheWholeEvaluation) {
  std::vector<FrameLabels> gt, res;
  randomFrames(99, gt, res);
  const KittiEvaluator ev = bevEvaluator();
  const auto all = evaluateByRange(ev, gt, res, {KittiRangeBin{}});
  const KittiEvaluationResult whole = ev.evaluate(gt, res);
  for (KittiDifficulty d : kKittiDifficulties) {
    const auto& a = all[0].result.get(KittiMetric::kBev, KittiClass::kCar, d);
    const auto& b = whole.get(KittiMetric::kBev, KittiClass::kCar, d);
    EXPECT_EQ(a.ap_11, b.ap_11);
    EXPECT_EQ(a.ap_40_recall, b.ap_40_recall);
    EXPECT_EQ(a.tp, b.tp);
    EXPECT_EQ(a.fp, b.fp);
  }
}

TEST(RangeBins, DetectionsAreBinnedByTheirOwnDistance) {
  // A car labelled at 20.2 m and detected at 19.8 m (IoU 0.64 > 0.5 with the loose overlap):
  // over all ranges a hit; by range (Waymo) a false positive of 0-20 and a miss of 20-40.
  std::vector<FrameLabels> gt = makeFrames(1), res = makeFrames(1);
  gt[0].objects.push_back(squareCar(0.0, 20.2 + kKittiLidarOriginZ));
  res[0].objects.push_back(withScore(squareCar(0.0, 19.8 + kKittiLidarOriginZ), 1.0f));
  // A DontCare region has no distance: it stays in every bin.
  KittiObject dc = makeObject("DontCare", 0, 0, 10, 10, -1000, -1000, -1000, -1, -1, -1, -10);
  gt[0].objects.push_back(dc);
  for (const auto& bin : kittiDefaultRangeBins()) {
    const auto sel = selectRangeBin(gt, bin);
    ASSERT_EQ(sel.size(), 1u);
    EXPECT_EQ(sel[0].id, gt[0].id);
    EXPECT_EQ(sel[0].objects.back().type, "DontCare");
  }
  KittiEvaluator::Options o;
  o.loose_overlap = true;
  o.image = o.orientation = o.box3d = false;
  const KittiEvaluator ev(o);
  const KittiEvaluationResult whole = ev.evaluate(gt, res);
  EXPECT_EQ(whole.get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kHard).tp.at(0), 1);
  const auto ranges = evaluateByRange(ev, gt, res, kittiDefaultRangeBins());
  const auto& near =
      ranges[0].result.get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kHard);
  const auto& mid =
      ranges[1].result.get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kHard);
  EXPECT_EQ(near.n_gt, 0);
  EXPECT_EQ(near.n_detections, 1);
  EXPECT_TRUE(near.valid);
  EXPECT_EQ(near.ap_11, 0.0);
  EXPECT_EQ(mid.n_gt, 1);
  EXPECT_EQ(mid.n_detections, 0);
  EXPECT_EQ(mid.ap_11_recall, 0.0);
  EXPECT_FALSE(
      ranges[2].result.get(KittiMetric::kBev, KittiClass::kCar, KittiDifficulty::kHard).valid);
}

TEST(RangeBins, RejectsEmptyAndOverlappingBins) {
  const KittiEvaluator ev = bevEvaluator();
  std::vector<FrameLabels> f = makeFrames(1);
  EXPECT_THROW(evaluateByRange(ev, f, f, {KittiRangeBin{20.0, 20.0}}), std::invalid_argument);
  EXPECT_THROW(evaluateByRange(ev, f, f, {KittiRangeBin{0.0, 30.0}, KittiRangeBin{20.0, 40.0}}),
               std::invalid_argument);
  EXPECT_NO_THROW(evaluateByRange(ev, f, f, {KittiRangeBin{0.0, 30.0}, KittiRangeBin{40.0, 50.0}}));
}

TEST(RangeBins, TableAndJson) {
  std::vector<FrameLabels> gt, res;
  randomFrames(5, gt, res);
  const KittiEvaluator ev = bevEvaluator();
  const auto ranges = evaluateByRange(ev, gt, res, kittiDefaultRangeBins());
  const std::string table = formatKittiRangeTable(ranges, KittiMetric::kBev);
  for (const char* key : {"0-20", "20-40", "40+", "max recall", "Car", "Cyclist"})
    EXPECT_NE(table.find(key), std::string::npos) << table;
  EXPECT_TRUE(formatKittiRangeTable(ranges, KittiMetric::kImage).empty());
  const std::string plain = kittiResultToJson(ev.evaluate(gt, res));
  EXPECT_EQ(plain.find("\"range\""), std::string::npos);
  const std::string with = kittiResultToJson(ev.evaluate(gt, res), 2, ranges);
  EXPECT_NE(with.find("\"range\""), std::string::npos);
  EXPECT_NE(with.find("\"40+\""), std::string::npos);
  EXPECT_NE(with.find("\"recall_max\""), std::string::npos);
}
