// The box errors of matched detections (evaluation/box_errors.h) against plain references on
// random boxes: the matching against a brute-force search written from the rule, the error
// components against polar coordinates, the BEV IoU of every component's substitution against a
// point-sampling estimate of the footprints' overlap, the summaries against direct counts; and
// the KITTI frames' conversion (evaluation/kitti_bev_frames.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pcl_vote3deep/evaluation/box_errors.h"
#include "pcl_vote3deep/evaluation/kitti_bev_frames.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_box.h"

using namespace pcl_vote3deep;

namespace {

OrientedBox box(double x, double y, double yaw, double l = 3.9, double w = 1.6) {
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), -1.7f);
  b.length = static_cast<float>(l);
  b.width = static_cast<float>(w);
  b.height = 1.5f;
  b.yaw = static_cast<float>(yaw);
  return b;
}

/// Whether the ground-plane point (x, y) lies in the box's footprint (plain trigonometry).
bool inFootprint(const OrientedBox& b, double x, double y) {
  const double dx = x - b.bottom_center.x(), dy = y - b.bottom_center.y();
  const double a = std::cos(b.yaw) * dx + std::sin(b.yaw) * dy;
  const double c = -std::sin(b.yaw) * dx + std::cos(b.yaw) * dy;
  return std::abs(a) <= 0.5 * b.length && std::abs(c) <= 0.5 * b.width;
}

/// BEV IoU by counting the points of a fine grid over both footprints.
double sampledBevIou(const OrientedBox& p, const OrientedBox& q) {
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
  for (const OrientedBox* b : {&p, &q}) {
    const double r = 0.5 * std::hypot(b->length, b->width);
    lo_x = std::min(lo_x, b->bottom_center.x() - r);
    hi_x = std::max(hi_x, b->bottom_center.x() + r);
    lo_y = std::min(lo_y, b->bottom_center.y() - r);
    hi_y = std::max(hi_y, b->bottom_center.y() + r);
  }
  const int n = 500;
  long both = 0, either = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = lo_x + (i + 0.5) * (hi_x - lo_x) / n;
      const double y = lo_y + (j + 0.5) * (hi_y - lo_y) / n;
      const bool a = inFootprint(p, x, y), b = inFootprint(q, x, y);
      both += a && b;
      either += a || b;
    }
  return either == 0 ? 0.0 : static_cast<double>(both) / static_cast<double>(either);
}

/// The error components in polar coordinates: the detection's centre in the frame turned by the
/// truth's bearing.
void polarErrors(const OrientedBox& t, const OrientedBox& d, double& along, double& across) {
  const double bearing = std::atan2(t.bottom_center.y(), t.bottom_center.x());
  const double rd = std::hypot(d.bottom_center.x(), d.bottom_center.y());
  const double bd = std::atan2(d.bottom_center.y(), d.bottom_center.x());
  along = rd * std::cos(bd - bearing) - std::hypot(t.bottom_center.x(), t.bottom_center.y());
  across = rd * std::sin(bd - bearing);
}

/// Random frames: cars around the sensor, detections near some of them (and strays), random
/// scores, some truths not counted, some of another class.
std::vector<BevFrame> randomFrames(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> pos(-40.0, 40.0), unit(0.0, 1.0), yaw(-kPi, kPi);
  std::normal_distribution<double> noise(0.0, 0.6);
  std::vector<BevFrame> frames(static_cast<std::size_t>(count));
  for (BevFrame& f : frames) {
    const int cars = 1 + static_cast<int>(unit(rng) * 6);
    for (int i = 0; i < cars; ++i) {
      const OrientedBox t =
          box(pos(rng), pos(rng), yaw(rng), 3.4 + unit(rng), 1.5 + 0.3 * unit(rng));
      f.truths.push_back({unit(rng) < 0.15 ? "Van" : "Car", t, unit(rng) > 0.2});
      const int dets = static_cast<int>(unit(rng) * 3);
      for (int k = 0; k < dets; ++k)
        f.detections.push_back(
            {"Car", static_cast<float>(unit(rng) * 4 - 2),
             box(t.bottom_center.x() + noise(rng), t.bottom_center.y() + noise(rng),
                 t.yaw + 0.4 * noise(rng) + (unit(rng) < 0.2 ? kPi : 0.0), t.length + noise(rng),
                 t.width + 0.3 * noise(rng))});
    }
    for (int k = 0; k < 2; ++k)
      f.detections.push_back({unit(rng) < 0.5 ? "Car" : "Pedestrian", static_cast<float>(unit(rng)),
                              box(pos(rng), pos(rng), yaw(rng))});
  }
  return frames;
}

struct Pair {
  std::size_t frame, truth, detection;
};

/// The matching rule, brute force: repeatedly take the best-scoring detection not yet handled
/// (the earlier on ties), list every unmatched truth of the class with its overlap and distance,
/// and take the best overlap at or above min_overlap, else the nearest within the distance.
std::vector<Pair> referenceMatches(const std::vector<BevFrame>& frames,
                                   const BoxErrorParameters& p) {
  std::vector<Pair> out;
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const BevFrame& f = frames[fi];
    std::vector<char> handled(f.detections.size(), 0), taken(f.truths.size(), 0);
    for (;;) {
      int next = -1;
      for (std::size_t i = 0; i < f.detections.size(); ++i) {
        const BevDetection& d = f.detections[i];
        if (handled[i] || d.type != p.type || d.score < p.threshold) continue;
        if (next < 0 || d.score > f.detections[static_cast<std::size_t>(next)].score)
          next = static_cast<int>(i);
      }
      if (next < 0) break;
      const std::size_t i = static_cast<std::size_t>(next);
      handled[i] = 1;
      int best = -1;
      double best_o = 0.0;
      for (std::size_t t = 0; t < f.truths.size(); ++t) {
        if (taken[t] || f.truths[t].type != p.type) continue;
        const double o = bevOverlap(f.detections[i].box, f.truths[t].box);
        if (o >= p.min_overlap && (best < 0 || o > best_o)) best = static_cast<int>(t), best_o = o;
      }
      if (best < 0) {
        double best_d = 0.0;
        for (std::size_t t = 0; t < f.truths.size(); ++t) {
          if (taken[t] || f.truths[t].type != p.type) continue;
          const double d =
              std::hypot(f.detections[i].box.bottom_center.x() - f.truths[t].box.bottom_center.x(),
                         f.detections[i].box.bottom_center.y() - f.truths[t].box.bottom_center.y());
          if (d <= p.max_centre_distance && (best < 0 || d < best_d))
            best = static_cast<int>(t), best_d = d;
        }
      }
      if (best < 0) continue;
      taken[static_cast<std::size_t>(best)] = 1;
      out.push_back({fi, static_cast<std::size_t>(best), i});
    }
  }
  return out;
}

}  // namespace

TEST(BoxErrors, MatchingAgreesWithABruteForceSearch) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<BevFrame> frames = randomFrames(rng, 6);
    BoxErrorParameters p;
    p.threshold = trial % 2 == 0 ? -1e9f : 0.0f;
    p.max_centre_distance = trial % 3 == 0 ? 0.0 : 1.0;
    const std::vector<BoxError> got = matchBoxErrors(frames, p);
    const std::vector<Pair> want = referenceMatches(frames, p);
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].frame, want[k].frame);
      EXPECT_EQ(got[k].truth, want[k].truth);
      EXPECT_EQ(got[k].detection, want[k].detection);
      const BevFrame& f = frames[got[k].frame];
      EXPECT_EQ(got[k].counted, f.truths[got[k].truth].counted);
      EXPECT_EQ(got[k].score, f.detections[got[k].detection].score);
    }
  }
}

TEST(BoxErrors, ComponentsAgreeWithPolarCoordinatesAndSampledOverlaps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), unit(0.0, 1.0), yaw(-kPi, kPi);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int trial = 0; trial < 60; ++trial) {
    const OrientedBox t = box(pos(rng), pos(rng), yaw(rng), 3.5 + unit(rng), 1.5 + 0.3 * unit(rng));
    OrientedBox d = box(t.bottom_center.x() + noise(rng), t.bottom_center.y() + noise(rng),
                        t.yaw + noise(rng), t.length + noise(rng), t.width + 0.4 * noise(rng));
    d.height = t.height + 0.2f;
    d.bottom_center.z() = t.bottom_center.z() - 0.1f;
    const BoxError e = boxErrorOf(t, d);
    double along = 0, across = 0;
    polarErrors(t, d, along, across);
    EXPECT_NEAR(e.along_ray, along, 1e-4);
    EXPECT_NEAR(e.across_ray, across, 1e-4);
    EXPECT_NEAR(e.range, std::hypot(t.bottom_center.x(), t.bottom_center.y()), 1e-5);
    EXPECT_NEAR(e.length, d.length - t.length, 1e-6);
    EXPECT_NEAR(e.width, d.width - t.width, 1e-6);
    EXPECT_NEAR(e.height, 0.2, 1e-5);
    EXPECT_NEAR(e.bottom, -0.1, 1e-5);
    // Headings: the plain difference brought into the half-open interval by whole turns.
    double h360 = (d.yaw - t.yaw) * 180.0 / kPi;
    while (h360 >= 180.0) h360 -= 360.0;
    while (h360 < -180.0) h360 += 360.0;
    double h180 = h360;
    while (h180 >= 90.0) h180 -= 180.0;
    while (h180 < -90.0) h180 += 180.0;
    EXPECT_NEAR(e.heading_360, h360, 1e-3);
    EXPECT_NEAR(e.heading_180, h180, 1e-3);
    EXPECT_NEAR(e.bev_iou, sampledBevIou(t, d), 0.01);
    for (std::size_t k = 0; k < kBoxComponentCount; ++k) {
      const OrientedBox s = withTruthComponent(d, t, kBoxComponents[k]);
      EXPECT_NEAR(e.bev_iou_with[k], sampledBevIou(t, s), 0.01)
          << boxComponentName(kBoxComponents[k]);
      // The substituted component is the truth's, the others stay the detection's.
      const BoxError se = boxErrorOf(t, s);
      switch (kBoxComponents[k]) {
        case BoxComponent::kAlongRay:
          EXPECT_NEAR(se.along_ray, 0.0, 1e-4);
          EXPECT_NEAR(se.across_ray, e.across_ray, 1e-4);
          break;
        case BoxComponent::kAcrossRay:
          EXPECT_NEAR(se.across_ray, 0.0, 1e-4);
          EXPECT_NEAR(se.along_ray, e.along_ray, 1e-4);
          break;
        case BoxComponent::kCentre:
          EXPECT_NEAR(se.along_ray, 0.0, 1e-4);
          EXPECT_NEAR(se.across_ray, 0.0, 1e-4);
          break;
        case BoxComponent::kLength:
          EXPECT_EQ(s.length, t.length);
          EXPECT_EQ(s.width, d.width);
          break;
        case BoxComponent::kWidth:
          EXPECT_EQ(s.width, t.width);
          EXPECT_EQ(s.length, d.length);
          break;
        case BoxComponent::kFootprintSize:
          EXPECT_EQ(s.length, t.length);
          EXPECT_EQ(s.width, t.width);
          break;
        case BoxComponent::kHeading:
          EXPECT_EQ(s.yaw, t.yaw);
          EXPECT_EQ(s.bottom_center, d.bottom_center);
          break;
      }
      EXPECT_EQ(s.height, d.height);
      EXPECT_EQ(s.bottom_center.z(), d.bottom_center.z());
    }
  }
  // A half turn leaves the footprint: IoU 1, heading 0 mod 180, 180 mod 360.
  const OrientedBox t = box(10, 5, 0.3);
  const BoxError flipped = boxErrorOf(t, box(10, 5, 0.3 + kPi));
  EXPECT_NEAR(flipped.bev_iou, 1.0, 1e-5);
  EXPECT_NEAR(std::abs(flipped.heading_360), 180.0, 1e-3);
  EXPECT_NEAR(flipped.heading_180, 0.0, 1e-3);
}

TEST(BoxErrors, SummariesCountWhatTheMatchesHold) {
  std::mt19937 rng(3);
  const std::vector<BevFrame> frames = randomFrames(rng, 30);
  const std::vector<BoxError> errors = matchBoxErrors(frames, BoxErrorParameters());
  const std::vector<KittiRangeBin> bins = kittiDefaultRangeBins();
  const std::vector<BoxErrorSummary> s = summariseBoxErrors(frames, errors, "Car", bins, 0.7);
  ASSERT_EQ(s.size(), bins.size() + 1);
  int sum_truths = 0, sum_matched = 0;
  for (std::size_t b = 0; b < s.size(); ++b) {
    int truths = 0, matched = 0, below = 0, none = 0, turned = 0;
    std::array<int, kBoxComponentCount> lifted{};
    std::vector<double> along;
    for (const BevFrame& f : frames)
      for (const BevTruth& t : f.truths)
        truths += t.type == "Car" && t.counted &&
                  s[b].bin.contains(std::hypot(t.box.bottom_center.x(), t.box.bottom_center.y()));
    for (const BoxError& e : errors) {
      if (!e.counted || !s[b].bin.contains(e.range)) continue;
      ++matched;
      along.push_back(e.along_ray);
      turned += std::abs(e.heading_360) > 90.0;
      if (e.bev_iou >= 0.7) continue;
      ++below;
      bool any = false;
      for (std::size_t k = 0; k < kBoxComponentCount; ++k)
        if (e.bev_iou_with[k] >= 0.7) ++lifted[k], any = true;
      none += !any;
    }
    EXPECT_EQ(s[b].truths, truths);
    EXPECT_EQ(s[b].matched, matched);
    EXPECT_EQ(s[b].below_target, below);
    EXPECT_EQ(s[b].lifted_by_none, none);
    EXPECT_EQ(s[b].half_turned, turned);
    EXPECT_EQ(s[b].lifted, lifted);
    if (b + 1 < s.size()) sum_truths += truths, sum_matched += matched;
    // The median: the middle order statistic (or the mean of the two middle ones).
    std::sort(along.begin(), along.end());
    if (!along.empty()) {
      const std::size_t n = along.size();
      const double med = n % 2 ? along[n / 2] : 0.5 * (along[n / 2 - 1] + along[n / 2]);
      EXPECT_NEAR(s[b].along_ray.q50, med, 1e-12);
    }
  }
  EXPECT_EQ(s.back().truths, sum_truths);
  EXPECT_EQ(s.back().matched, sum_matched);
  EXPECT_GT(sum_matched, 20);
  const std::string tables = boxErrorTables(s);
  EXPECT_NE(tables.find("| 0-20 m |"), std::string::npos);
  EXPECT_NE(tables.find("| all |"), std::string::npos);
  EXPECT_NE(tables.find("along ray"), std::string::npos);
  EXPECT_NE(boxErrorList(errors, std::vector<std::string>(30, "f")).find("| f |"),
            std::string::npos);
}

TEST(BoxErrors, RejectsInvalidParameters) {
  BoxErrorParameters p;
  p.min_overlap = 0.0;
  EXPECT_THROW(matchBoxErrors({}, p), std::invalid_argument);
  p.min_overlap = 0.3;
  p.max_centre_distance = -1.0;
  EXPECT_THROW(matchBoxErrors({}, p), std::invalid_argument);
  p.max_centre_distance = std::nan("");
  EXPECT_THROW(matchBoxErrors({}, p), std::invalid_argument);
  EXPECT_THROW(summariseBoxErrors({}, {}, "Car", {}, 0.7), std::invalid_argument);
  EXPECT_THROW(summariseBoxErrors({}, {}, "Car", kittiDefaultRangeBins(), 1.5),
               std::invalid_argument);
  EXPECT_EQ(errorQuantiles({}).q50, 0.0);
}

TEST(KittiBevFrames, TurnsLabelsAndResultsThroughTheCalibration) {
  const KittiCalibration calib = KittiCalibration::axisSwap();
  const OrientedBox b = box(12, -3, 0.4);
  KittiObject car = labelFromSensorBox(b, "Car", calib);
  car.bbox = Eigen::Vector4f(100, 100, 200, 180);  // 80 px tall
  KittiObject hidden = car;
  hidden.occlusion = 3;  // outside every difficulty
  KittiObject dontcare;
  dontcare.type = "DontCare";
  KittiObject result = car;
  result.score = 1.5f;
  result.has_score = true;
  const std::vector<BevFrame> f =
      kittiBevFrames({{"000001", {car, hidden, dontcare}}}, {{"000001", {result}}}, {calib});
  ASSERT_EQ(f.size(), 1u);
  ASSERT_EQ(f[0].truths.size(), 2u);
  EXPECT_TRUE(f[0].truths[0].counted);
  EXPECT_FALSE(f[0].truths[1].counted);
  EXPECT_NEAR(bevOverlap(f[0].truths[0].box, b), 1.0, 1e-4);
  ASSERT_EQ(f[0].detections.size(), 1u);
  EXPECT_EQ(f[0].detections[0].score, 1.5f);
  EXPECT_THROW(kittiBevFrames({{"000001", {}}}, {{"000002", {}}}, {calib}), std::invalid_argument);
  EXPECT_THROW(kittiBevFrames({{"000001", {}}}, {}, {calib}), std::invalid_argument);
}
