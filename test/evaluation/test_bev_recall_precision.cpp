// Recall and precision by range in the bird's-eye view (evaluation/bev_recall_precision.h) and
// Wilson's interval (evaluation/proportion_interval.h): hand-made frames whose counts are known,
// and the interval against a brute-force scan of the proportions its score test accepts.
#include <gtest/gtest.h>

#include <cmath>

#include "pcl_vote3deep/evaluation/bev_recall_precision.h"

using namespace pcl_vote3deep;

namespace {

OrientedBox box(float x, float y, float yaw = 0.0f) {
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(x, y, -1.7f);
  b.length = 3.9f, b.width = 1.6f, b.height = 1.5f, b.yaw = yaw;
  return b;
}

}  // namespace

TEST(ProportionInterval, MatchesABruteForceScoreTest) {
  // Reference: the p on a fine grid with |k/n - p| <= z sqrt(p (1 - p) / n), z the 95th percentile.
  const double z = 1.6448536269514722;
  for (int n : {1, 3, 10, 47}) {
    for (int k = 0; k <= n; ++k) {
      double lo = 1.0, hi = 0.0;
      for (int i = 0; i <= 200000; ++i) {
        const double p = i / 200000.0;
        if (std::abs(static_cast<double>(k) / n - p) <= z * std::sqrt(p * (1 - p) / n) + 1e-12)
          lo = std::min(lo, p), hi = std::max(hi, p);
      }
      const ProportionInterval w = wilsonInterval(k, n, 0.9);
      EXPECT_NEAR(w.lower, lo, 2e-5) << k << " of " << n;
      EXPECT_NEAR(w.upper, hi, 2e-5) << k << " of " << n;
      EXPECT_DOUBLE_EQ(w.estimate, static_cast<double>(k) / n);
    }
  }
  const ProportionInterval none = wilsonInterval(0, 0);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(none.upper, 1.0);
  EXPECT_THROW(wilsonInterval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilsonInterval(1, 2, 1.0), std::invalid_argument);
}

TEST(BevRecallPrecision, CountsMatchesByRange) {
  BevFrame f;
  f.truths = {{"Car", box(10, 0), true},   // found
              {"Car", box(30, 0), true},   // missed
              {"Car", box(50, 5), false},  // ignored, matched: neither true nor false
              {"Van", box(15, 8), true},   // a car detection on it is ignored
              {"Pedestrian", box(5, 5), true}};
  f.detections = {{"Car", 2.0f, box(10.2f, 0.1f)},    // true, 0-20
                  {"Car", 1.5f, box(10.1f, 0.0f)},    // duplicate: false, 0-20
                  {"Car", 1.0f, box(50, 5.1f)},       // on the ignored truth
                  {"Car", 0.9f, box(15, 8)},          // on the van
                  {"Car", 0.5f, box(25, -10)},        // false, 20-40
                  {"Car", -2.0f, box(30, 0)},         // below the threshold
                  {"Pedestrian", 3.0f, box(30, 0)}};  // another class
  BevMatchParameters p;
  p.type = "Car";
  p.neighbour_types = {"Van"};
  p.threshold = -1.0f;
  const auto c = bevRecallPrecisionByRange({f}, p, kittiDefaultRangeBins());
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].truths, 1);
  EXPECT_EQ(c[0].found, 1);
  EXPECT_EQ(c[0].detections, 2);
  EXPECT_EQ(c[0].true_detections, 1);
  EXPECT_EQ(c[0].ignored_detections, 1);  // the van
  EXPECT_EQ(c[1].truths, 1);
  EXPECT_EQ(c[1].found, 0);
  EXPECT_EQ(c[1].detections, 1);
  EXPECT_EQ(c[1].true_detections, 0);
  EXPECT_EQ(c[2].truths, 0);
  EXPECT_EQ(c[2].ignored_detections, 1);
  EXPECT_EQ(c[3].truths, 2);
  EXPECT_EQ(c[3].found, 1);
  EXPECT_EQ(c[3].detections, 3);
  EXPECT_EQ(c[3].true_detections, 1);
  EXPECT_DOUBLE_EQ(c[3].recall().estimate, 0.5);
  // A lower threshold takes the detection at -2 too: it finds the 30 m car.
  p.threshold = -3.0f;
  const auto all = bevRecallPrecisionByRange({f}, p, kittiDefaultRangeBins());
  EXPECT_EQ(all[1].found, 1);
  EXPECT_EQ(all[3].true_detections, 2);
  // A turned box misses IoU 0.7 but meets 0.3.
  BevFrame g;
  g.truths = {{"Car", box(10, 0), true}};
  g.detections = {{"Car", 1.0f, box(10, 0, 0.6f)}};
  EXPECT_EQ(bevRecallPrecisionByRange({g}, p, kittiDefaultRangeBins())[3].found, 0);
  p.min_overlap = 0.3;
  EXPECT_EQ(bevRecallPrecisionByRange({g}, p, kittiDefaultRangeBins())[3].found, 1);
  p.min_overlap = 0.0;
  EXPECT_THROW(bevRecallPrecisionByRange({g}, p, kittiDefaultRangeBins()), std::invalid_argument);
}
