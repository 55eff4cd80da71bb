// fitBox: a car's box fitted to the faces a sensor sees recovers synthetic boxes (L-shapes and
// single faces, noisy, random poses), reaches the brute-force minimum of its objective, and
// falls back to the prior box on degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/detection_test_support.h"
#include "pcl_vote3deep/detection/box_fit.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

using namespace pcl_vote3deep;

namespace {

const KittiLabelConvention kCar = *kittiLabelConvention("Car");

/// The points a sensor at `sensor` sees of `box`: on each side facing it, five rows from 0.3 m
/// above the bottom to the top (the roof's edge), a point every `spacing` m along the side, with
/// Gaussian noise.
std::vector<Eigen::Vector3f> visibleFaces(const OrientedBox& box, const Eigen::Vector2f& sensor,
                                          float spacing, float noise, std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, noise);
  const float c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Eigen::Vector2f e1(c, s), e2(-s, c), centre = box.bottom_center.head<2>();
  const Eigen::Vector2f normals[4] = {e1, -e1, e2, -e2};
  const float half_n[4] = {0.5f * box.length, 0.5f * box.length, 0.5f * box.width,
                           0.5f * box.width};
  const float half_t[4] = {0.5f * box.width, 0.5f * box.width, 0.5f * box.length,
                           0.5f * box.length};
  std::vector<Eigen::Vector3f> out;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2f mid = centre + half_n[k] * normals[k];
    if (normals[k].dot(sensor - mid) <= 0.0f) continue;  // faces away from the sensor
    const Eigen::Vector2f t(-normals[k].y(), normals[k].x());
    for (int row = 0; row <= 4; ++row) {
      const float z = 0.3f + (box.height - 0.3f) * static_cast<float>(row) / 4.0f;
      for (float u = -half_t[k]; u <= half_t[k]; u += spacing) {
        const Eigen::Vector2f q = mid + u * t;
        out.emplace_back(q.x() + n(rng), q.y() + n(rng), box.bottom_center.z() + z + n(rng));
      }
    }
  }
  return out;
}

/// A car with a size drawn from the prior (within 1.5 spreads), at range r and bearing phi from
/// the origin, heading h, on a road at z = -1.7.
OrientedBox randomCar(std::mt19937& rng, double r, double phi, double h) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  auto draw = [&](const KittiLabelDimension& d) {
    return d.mean + d.sd * std::clamp(g(rng), -1.5f, 1.5f);
  };
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(static_cast<float>(r * std::cos(phi)),
                                    static_cast<float>(r * std::sin(phi)), -1.7f);
  b.length = draw(kCar.length);
  b.width = draw(kCar.width);
  b.height = draw(kCar.height);
  b.yaw = static_cast<float>(h);
  return b;
}

/// The detector's box for a car: the prior's mean size, off by up to 0.3 m and 20 degrees.
OrientedBox detectionOf(const OrientedBox& truth, std::mt19937& rng) {
  std::uniform_real_distribution<float> off(-0.3f, 0.3f), turn(-0.35f, 0.35f);
  OrientedBox d = truth;
  d.bottom_center += Eigen::Vector3f(off(rng), off(rng), 0.0f);
  d.length = kCar.length.mean;
  d.width = kCar.width.mean;
  d.height = kCar.height.mean;
  d.yaw += turn(rng);
  return d;
}

BoxFitOptions fourBinOptions() {
  BoxFitOptions o;
  o.heading.half_width = 0.5 * kPi / 4.0;  // +- half a bin at 4 bins over a half turn
  return o;
}

}  // namespace

TEST(BoxFit, RecoversLShapesSeenFromASensor) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(0.0, kTwoPi), dist(6.0, 35.0), bearing(-0.8, 0.8);
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  int good = 0, better = 0, l_shapes = 0;
  double sum_iou = 0.0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const OrientedBox truth = randomCar(rng, dist(rng), bearing(rng), ang(rng));
    const auto points = visibleFaces(truth, sensor, 0.08f, 0.02f, rng);
    const OrientedBox det = detectionOf(truth, rng);
    const OrientedBox fit =
        fitBox(points, det, sensor, truth.bottom_center.z(), kCar, fourBinOptions());
    const double iou = bevOverlap(fit, truth), before = bevOverlap(det, truth);
    good += iou >= 0.7;
    better += iou > before;
    sum_iou += iou;
    // Both a side and an end face the sensor unless it looks along an axis.
    const Eigen::Vector2f rel = sensor - truth.bottom_center.head<2>();
    const float ca = std::abs(std::cos(truth.yaw) * rel.x() + std::sin(truth.yaw) * rel.y());
    const float cb = std::abs(-std::sin(truth.yaw) * rel.x() + std::cos(truth.yaw) * rel.y());
    l_shapes += ca > 0.5f * truth.length && cb > 0.5f * truth.width;
    // The points only raise a size above the prior's mean: a lower car keeps the mean.
    EXPECT_GE(fit.height, kCar.height.mean - 1e-4f) << "trial " << t;
    EXPECT_LE(fit.height, std::max(truth.height, kCar.height.mean) + 0.08f) << "trial " << t;
  }
  EXPECT_GE(good, trials * 95 / 100) << "mean BEV IoU " << sum_iou / trials;
  EXPECT_GE(sum_iou / trials, 0.82);
  EXPECT_GE(better, trials * 9 / 10);
  EXPECT_GE(l_shapes, trials / 2);  // the poses are mostly L-shapes
}

TEST(BoxFit, QuarterTurnKeepsTheBetterOfTheTwoAxesAsAPlainReference) {
  // Reference: the fit at the searched heading and at that heading turned a quarter turn, each
  // with the heading search off, and the one of lower objective.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ang(0.0, kTwoPi), dist(6.0, 30.0), bearing(-0.8, 0.8);
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  int recovered = 0, recovered_without = 0;
  const int trials = 60;
  for (int t = 0; t < trials; ++t) {
    const OrientedBox truth = randomCar(rng, dist(rng), bearing(rng), ang(rng));
    const auto points = visibleFaces(truth, sensor, 0.08f, 0.02f, rng);
    // The orientation bin's box turned a quarter turn from the car: the length across it.
    OrientedBox det = detectionOf(truth, rng);
    det.yaw += static_cast<float>(0.5 * kPi);
    BoxFitOptions o;
    o.heading.half_width = 0.25 * kPi;  // +- half a bin at 2 bins
    o.quarter_turn = true;
    const OrientedBox fit = fitBox(points, det, sensor, truth.bottom_center.z(), kCar, o);

    BoxFitOptions plain = o;
    plain.quarter_turn = false;
    const OrientedBox first = fitBox(points, det, sensor, truth.bottom_center.z(), kCar, plain);
    OrientedBox start = det;
    start.yaw = first.yaw + (first.yaw <= det.yaw ? 0.5f : -0.5f) * kPiF;
    plain.heading.half_width = 0.0;
    const OrientedBox second = fitBox(points, start, sensor, truth.bottom_center.z(), kCar, plain);
    const double c1 = boxFitCost(points, first, sensor, kCar, plain);
    const double c2 = boxFitCost(points, second, sensor, kCar, plain);
    const OrientedBox& want = c2 < c1 ? second : first;
    EXPECT_NEAR(fit.yaw, want.yaw, 1e-4) << "trial " << t;
    EXPECT_NEAR(fit.length, want.length, 1e-3) << "trial " << t;
    EXPECT_NEAR(fit.width, want.width, 1e-3) << "trial " << t;
    EXPECT_NEAR((fit.bottom_center - want.bottom_center).norm(), 0.0, 1e-3) << "trial " << t;
    EXPECT_LE(boxFitCost(points, fit, sensor, kCar, plain), std::min(c1, c2) * (1.0 + 1e-5));
    recovered += bevOverlap(fit, truth) >= 0.7;
    recovered_without += bevOverlap(first, truth) >= 0.7;
  }
  // Without the turn the length stays across the car wherever the bin put it there.
  EXPECT_GE(recovered, trials * 9 / 10);
  EXPECT_LT(recovered_without, recovered);
}

TEST(BoxFit, HeadingBandSearchesTheHeadingOnTheLowPointsOnly) {
  // Reference: refineHeading on the points at most heading_band above the bottom (relative to
  // the box centre, as fitBox passes them), all of them where too few are that low.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0.0, kTwoPi), dist(6.0, 30.0), bearing(-0.8, 0.8);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  for (int t = 0; t < 40; ++t) {
    const OrientedBox truth = randomCar(rng, dist(rng), bearing(rng), ang(rng));
    auto points = visibleFaces(truth, sensor, 0.08f, 0.02f, rng);
    // A roof of points scattered over the footprint, which blurs the L.
    for (int k = 0; k < 150; ++k) {
      const float a = (u(rng) - 0.5f) * truth.length, b = (u(rng) - 0.5f) * truth.width;
      points.emplace_back(
          truth.bottom_center.x() + std::cos(truth.yaw) * a - std::sin(truth.yaw) * b,
          truth.bottom_center.y() + std::sin(truth.yaw) * a + std::cos(truth.yaw) * b,
          truth.bottom_center.z() + truth.height);
    }
    const OrientedBox det = detectionOf(truth, rng);
    BoxFitOptions o = fourBinOptions();
    o.heading_band = t % 4 == 0 ? 0.2f : kBoxFitHeadingBand;  // 0.2: too few, all of them
    const OrientedBox fit = fitBox(points, det, sensor, truth.bottom_center.z(), kCar, o);
    std::vector<Eigen::Vector2f> low, all;
    for (const Eigen::Vector3f& p : points) {
      const Eigen::Vector2f q = p.head<2>() - det.bottom_center.head<2>();
      all.push_back(q);
      if (p.z() <= truth.bottom_center.z() + o.heading_band) low.push_back(q);
    }
    const bool few = static_cast<int>(low.size()) < o.heading.min_points;
    const double want = refineHeading(few ? all : low, det.yaw, o.heading);
    EXPECT_NEAR(fit.yaw, want, 1e-6) << "trial " << t;
    if (t % 4 == 0) {
      EXPECT_TRUE(few) << "trial " << t;
    }
  }
  BoxFitOptions bad;
  bad.heading_band = -1.0f;
  EXPECT_THROW(fitBox({}, OrientedBox(), Eigen::Vector2f::Zero(), std::nullopt, kCar, bad),
               std::invalid_argument);
}

TEST(BoxFit, RecoversSingleFacesWithThePriorLength) {
  // The sensor straight behind (or before) the car: it sees one end only, so the length is the
  // prior's, extended away from the sensor, and the width the end's (or the prior's, if wider).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> dist(8.0, 30.0), skew(-0.01, 0.01);
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  int good = 0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    const double r = dist(rng);
    const double h = (t % 2 ? kPi : 0.0) + skew(rng);
    OrientedBox truth = randomCar(rng, r, 0.0, h);
    truth.length = kCar.length.mean + std::uniform_real_distribution<float>(-0.3f, 0.3f)(rng);
    const auto points = visibleFaces(truth, sensor, 0.05f, 0.02f, rng);
    // One face only.
    const Eigen::Vector2f rel = sensor - truth.bottom_center.head<2>();
    ASSERT_LT(std::abs(-std::sin(truth.yaw) * rel.x() + std::cos(truth.yaw) * rel.y()),
              0.5f * truth.width);
    const OrientedBox det = detectionOf(truth, rng);
    const OrientedBox fit =
        fitBox(points, det, sensor, truth.bottom_center.z(), kCar, fourBinOptions());
    good += bevOverlap(fit, truth) >= 0.7;
    EXPECT_NEAR(fit.length, kCar.length.mean, 0.05) << "trial " << t;
    // The width between the prior's mean and the end's: the points push, the prior holds.
    EXPECT_GE(fit.width, std::min(truth.width, kCar.width.mean) - 0.05f) << "trial " << t;
    EXPECT_LE(fit.width, std::max(truth.width, kCar.width.mean) + 0.05f) << "trial " << t;
    // The near end on the points: the box's near face within noise of the truth's.
    const float near_fit = fit.bottom_center.x() - 0.5f * fit.length * std::abs(std::cos(fit.yaw));
    const float near_truth = truth.bottom_center.x() - 0.5f * truth.length;
    EXPECT_NEAR(near_fit, near_truth, 0.08) << "trial " << t;
  }
  EXPECT_GE(good, trials * 95 / 100);
}

TEST(BoxFit, LongCarsGrowBeyondThePrior) {
  std::mt19937 rng(9);
  OrientedBox truth = randomCar(rng, 12.0, 0.6, 0.3);
  truth.length = 4.6f;  // within mean + 2 spreads
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  const auto points = visibleFaces(truth, sensor, 0.05f, 0.01f, rng);
  const OrientedBox fit = fitBox(points, detectionOf(truth, rng), sensor, truth.bottom_center.z(),
                                 kCar, fourBinOptions());
  EXPECT_GT(fit.length, 4.35f);  // most of the way from the prior's 3.88
  EXPECT_GT(bevOverlap(fit, truth), 0.85);
}

// The fit against a brute-force search of its objective: at the fitted heading, every
// combination of the four sides on a 0.1 m grid within 0.8 m of the fit's, and every height on a
// 0.02 m grid, costs at least what the fit costs.
TEST(BoxFit, ReachesTheBruteForceMinimumOfItsObjective) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ang(0.0, kTwoPi), dist(8.0, 30.0), bearing(-0.8, 0.8);
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  const BoxFitOptions opt = fourBinOptions();
  for (int t = 0; t < 8; ++t) {
    const OrientedBox truth = randomCar(rng, dist(rng), bearing(rng), ang(rng));
    auto points = visibleFaces(truth, sensor, 0.4f, 0.03f, rng);
    // A few stray points beside the car.
    std::uniform_real_distribution<float> stray(-2.5f, 2.5f);
    for (int k = 0; k < 3; ++k)
      points.push_back(truth.bottom_center + Eigen::Vector3f(stray(rng), stray(rng), 0.8f));
    const OrientedBox fit =
        fitBox(points, detectionOf(truth, rng), sensor, truth.bottom_center.z(), kCar, opt);
    const double fit_cost = boxFitCost(points, fit, sensor, kCar, opt);
    ASSERT_TRUE(std::isfinite(fit_cost));
    const double c = std::cos(fit.yaw), s = std::sin(fit.yaw);
    double grid_min = std::numeric_limits<double>::infinity();
    const int k = 8;
    for (int i0 = -k; i0 <= k; ++i0)
      for (int i1 = -k; i1 <= k; ++i1)
        for (int j0 = -k; j0 <= k; ++j0)
          for (int j1 = -k; j1 <= k; ++j1) {
            const double a0 = -0.5 * fit.length + 0.1 * i0, a1 = 0.5 * fit.length + 0.1 * i1;
            const double b0 = -0.5 * fit.width + 0.1 * j0, b1 = 0.5 * fit.width + 0.1 * j1;
            if (a1 <= a0 || b1 <= b0) continue;
            OrientedBox b = fit;
            const double ca = 0.5 * (a0 + a1), cb = 0.5 * (b0 + b1);
            b.bottom_center.x() = fit.bottom_center.x() + static_cast<float>(c * ca - s * cb);
            b.bottom_center.y() = fit.bottom_center.y() + static_cast<float>(s * ca + c * cb);
            b.length = static_cast<float>(a1 - a0);
            b.width = static_cast<float>(b1 - b0);
            grid_min = std::min(grid_min, boxFitCost(points, b, sensor, kCar, opt));
          }
    for (int i = -20; i <= 20; ++i) {
      OrientedBox b = fit;
      b.height = fit.height + 0.02f * static_cast<float>(i);
      grid_min = std::min(grid_min, boxFitCost(points, b, sensor, kCar, opt));
    }
    EXPECT_LE(fit_cost, grid_min + 1e-4 * std::abs(grid_min)) << "trial " << t;
  }
}

TEST(BoxFit, DegenerateInputsGiveThePriorBox) {
  OrientedBox det;
  det.bottom_center = Eigen::Vector3f(10.0f, 2.0f, -1.6f);
  det.length = 3.9f;
  det.width = 1.6f;
  det.height = 1.5f;
  det.yaw = 0.4f;
  const Eigen::Vector2f sensor(0.0f, 0.0f);
  const BoxFitOptions opt = fourBinOptions();
  auto isPrior = [&](const OrientedBox& b, float bottom) {
    EXPECT_EQ(b.length, kCar.length.mean);
    EXPECT_EQ(b.width, kCar.width.mean);
    EXPECT_EQ(b.height, kCar.height.mean);
    EXPECT_EQ(b.yaw, det.yaw);
    EXPECT_EQ(b.bottom_center.head<2>(), det.bottom_center.head<2>());
    EXPECT_EQ(b.bottom_center.z(), bottom);
  };
  isPrior(fitBox({}, det, sensor, std::nullopt, kCar, opt), det.bottom_center.z());
  isPrior(fitBox({}, det, sensor, -1.75f, kCar, opt), -1.75f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> few = {
      {10.0f, 2.0f, -1.0f}, {10.1f, 2.0f, -1.0f}, {nan, 1.0f, 1.0f}};
  isPrior(fitBox(few, det, sensor, std::nullopt, kCar, opt), det.bottom_center.z());
  // A non-finite sensor: nothing is known to be visible.
  std::vector<Eigen::Vector3f> many(50, Eigen::Vector3f(10.0f, 2.0f, -1.0f));
  isPrior(fitBox(many, det, Eigen::Vector2f(nan, 0.0f), std::nullopt, kCar, opt),
          det.bottom_center.z());

  // Coincident points and collinear ones (a line in the ground plane, or along the ray, or a
  // vertical pole): finite boxes within the prior's limits, the points covered.
  std::vector<std::vector<Eigen::Vector3f>> degenerate;
  degenerate.push_back(many);
  std::vector<Eigen::Vector3f> line, ray, pole;
  for (int i = 0; i < 40; ++i) {
    line.emplace_back(9.0f + 0.05f * i, 1.5f + 0.03f * i, -1.0f);
    ray.emplace_back(8.0f + 0.1f * i, 1.6f + 0.02f * i, -1.2f);
    pole.emplace_back(10.0f, 2.0f, -1.5f + 0.03f * i);
  }
  degenerate.push_back(line);
  degenerate.push_back(ray);
  degenerate.push_back(pole);
  for (const auto& pts : degenerate) {
    OrientedBox b;
    ASSERT_NO_THROW(b = fitBox(pts, det, sensor, std::nullopt, kCar, opt));
    ASSERT_TRUE(b.bottom_center.allFinite() && std::isfinite(b.yaw));
    EXPECT_GE(b.length, kCar.length.mean - 2.0f * kCar.length.sd - 1e-4f);
    EXPECT_LE(b.length, kCar.length.mean + 2.0f * kCar.length.sd + 1e-4f);
    EXPECT_GE(b.width, kCar.width.mean - 2.0f * kCar.width.sd - 1e-4f);
    EXPECT_LE(b.width, kCar.width.mean + 2.0f * kCar.width.sd + 1e-4f);
    EXPECT_LE(b.height, kCar.height.mean + 2.0f * kCar.height.sd + 1e-4f);
    EXPECT_LE(std::abs(b.yaw - det.yaw), opt.heading.half_width + 1e-6);
    int inside = 0;
    for (const auto& p : pts)
      inside += b.contains(p, 0.05f) || p.z() > b.bottom_center.z() + b.height;
    EXPECT_EQ(inside, static_cast<int>(pts.size()));
  }
}

TEST(BoxFit, RejectsInvalidOptionsAndPriors) {
  OrientedBox det;
  det.length = det.width = det.height = 1.0f;
  const std::vector<Eigen::Vector3f> pts(10, Eigen::Vector3f(1.0f, 0.0f, 0.5f));
  const Eigen::Vector2f sensor(-5.0f, 0.0f);
  BoxFitOptions bad;
  bad.outside_weight = 0.0f;
  EXPECT_THROW(fitBox(pts, det, sensor, std::nullopt, kCar, bad), std::invalid_argument);
  EXPECT_THROW(boxFitCost(pts, det, sensor, kCar, bad), std::invalid_argument);
  bad = BoxFitOptions();
  bad.visible_weight = -1.0f;
  EXPECT_THROW(fitBox(pts, det, sensor, std::nullopt, kCar, bad), std::invalid_argument);
  KittiLabelConvention flat = kCar;
  flat.width.sd = 0.0f;
  EXPECT_THROW(fitBox(pts, det, sensor, std::nullopt, flat, BoxFitOptions()),
               std::invalid_argument);
  OrientedBox nan_box = det;
  nan_box.yaw = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(fitBox(pts, nan_box, sensor, std::nullopt, kCar, BoxFitOptions()),
               std::invalid_argument);
  // A size beyond the prior's limits costs +infinity.
  OrientedBox huge = det;
  huge.length = 9.0f;
  EXPECT_TRUE(std::isinf(boxFitCost(pts, huge, sensor, kCar, BoxFitOptions())));
}

namespace {
/// The faces of `truth` a sensor at the origin (the cloud's sensor_origin_) sees, 5 cm apart,
/// as a cloud of intensity 0.5.
pcl::PointCloud<pcl::PointXYZI>::Ptr faceCloud(const OrientedBox& truth, unsigned seed) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  std::mt19937 rng(seed);
  for (const Eigen::Vector3f& q : visibleFaces(truth, Eigen::Vector2f::Zero(), 0.05f, 0.0f, rng)) {
    pcl::PointXYZI p;
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
    p.intensity = 0.5f;
    cloud->push_back(p);
  }
  return cloud;
}
}  // namespace

TEST(Vote3DeepDetector, BoxFitFitsListedClassesOnly) {
  const OrientedBox truth =
      OrientedBox::fromCenter(Eigen::Vector3f(12.0f, -3.0f, -0.9f), 4.3f, 1.75f, 1.5f, 0.65f);
  const auto cloud = faceCloud(truth, 1);
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 60.0f), cloud);
  std::vector<Detection> plain, fitted, other;
  det.detect(plain);
  ASSERT_FALSE(plain.empty());
  det.setBoxFit({"Car"});
  EXPECT_EQ(det.getBoxFit(), std::vector<std::string>{"Car"});
  // The model carries no prior and the detector knows no data set's: unfitted until one is given.
  std::vector<Detection> no_prior;
  det.detect(no_prior);
  ASSERT_EQ(no_prior.size(), plain.size());
  EXPECT_FLOAT_EQ(no_prior.front().box.length, plain.front().box.length);
  EXPECT_EQ(det.getBoxFitPrior("Car"), nullptr);
  det.setBoxFitPrior("Car", kCar);
  ASSERT_NE(det.getBoxFitPrior("Car"), nullptr);
  EXPECT_FLOAT_EQ(det.getBoxFitPrior("Car")->length.mean, kCar.length.mean);
  EXPECT_THROW(det.setBoxFitPrior("Car", BoxSizePrior()), std::invalid_argument);
  det.detect(fitted);
  ASSERT_EQ(fitted.size(), plain.size());
  EXPECT_FLOAT_EQ(fitted.front().score, plain.front().score);
  // The size and heading of the points' box, the box on them.
  EXPECT_NEAR(fitted.front().box.length, truth.length, 0.15f);
  EXPECT_NEAR(fitted.front().box.width, truth.width, 0.12f);
  EXPECT_NEAR(fitted.front().box.yaw, truth.yaw, 0.035f);
  EXPECT_GT(bevOverlap(fitted.front().box, truth), 0.85);
  EXPECT_GT(bevOverlap(fitted.front().box, truth), bevOverlap(plain.front().box, truth));
  // A class without a model is refused (issue 37 row 4); an empty list leaves the boxes.
  EXPECT_THROW(det.setBoxFit({"Cyclist"}), std::invalid_argument);
  det.setBoxFit({});
  det.detect(other);
  ASSERT_EQ(other.size(), plain.size());
  EXPECT_FLOAT_EQ(other.front().box.length, plain.front().box.length);
  EXPECT_FLOAT_EQ(other.front().box.bottom_center.x(), plain.front().box.bottom_center.x());
  EXPECT_THROW(det.setBoxFit({"Car"}, -1.0f), std::invalid_argument);
  EXPECT_THROW(det.setBoxFit({"Car"}, 0.2f, NAN), std::invalid_argument);
}

// A model of one's own class whose file asks for the box fit (a "Van" with its own size prior):
// configureFromModels runs the fit for it with that prior; explicit setters after it win.
TEST(Vote3DeepDetector, ConfigureFromModelsAppliesTheModelsRefinement) {
  const OrientedBox truth =
      OrientedBox::fromCenter(Eigen::Vector3f(12.0f, -3.0f, -0.9f), 5.6f, 2.0f, 1.9f, 0.65f);
  const auto cloud = faceCloud(truth, 2);
  // The van's prior: length 5.7 +- 0.2 m, width 1.95 +- 0.1 m (max_sds 2), unlike its fixed
  // box (5.2 x 2.2 x 2.1 m: the template plus 0.4 m) and unlike KITTI's car.
  const BoxSizePrior van_prior{{5.7f, 0.1f}, {1.95f, 0.05f}, {1.9f, 0.1f}};
  Model van = test::templateModel("Van", 4.8f, 1.8f, 1.7f, 4, 60.0f);
  Vote3DeepDetector<pcl::PointXYZI> plain_det;
  test::useTemplateModel(plain_det, van, cloud);  // no refinement in the metadata: none
  EXPECT_TRUE(plain_det.getBoxFit().empty());
  EXPECT_TRUE(plain_det.getHeadingRefinement().empty());
  std::vector<Detection> plain;
  plain_det.detect(plain);
  ASSERT_FALSE(plain.empty());
  EXPECT_FLOAT_EQ(plain.front().box.length, van.metadata.box.length);

  van.metadata.refinement = ModelRefinement{BoxRefinement::kBoxFit, van_prior};
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, van, cloud);
  EXPECT_EQ(det.getBoxFit(), std::vector<std::string>{"Van"});
  EXPECT_EQ(det.getHeadingRefinement(), std::vector<std::string>{"Van"});  // the fit's start
  EXPECT_TRUE(det.getCentreRefinement().empty());
  std::vector<Detection> fitted;
  det.detect(fitted);
  ASSERT_EQ(fitted.size(), plain.size());
  EXPECT_FLOAT_EQ(fitted.front().score, plain.front().score);
  // The size within the prior's range (mean +- 2 sd), the box on the points.
  EXPECT_GE(fitted.front().box.length, 5.5f - 1e-3f);
  EXPECT_LE(fitted.front().box.length, 5.9f + 1e-3f);
  EXPECT_GE(fitted.front().box.width, 1.85f - 1e-3f);
  EXPECT_LE(fitted.front().box.width, 2.05f + 1e-3f);
  EXPECT_GT(bevOverlap(fitted.front().box, truth), bevOverlap(plain.front().box, truth));
  EXPECT_GT(bevOverlap(fitted.front().box, truth), 0.8);

  // An explicit setter after configureFromModels wins: no box fit (the heading refinement the
  // model's box fit starts with stays), then the box fit again, with the model's prior.
  det.setBoxFit({});
  std::vector<Detection> heading_only;
  det.detect(heading_only);
  ASSERT_EQ(heading_only.size(), plain.size());
  EXPECT_FLOAT_EQ(heading_only.front().box.length, van.metadata.box.length);
  EXPECT_FLOAT_EQ(heading_only.front().box.width, van.metadata.box.width);
  det.setHeadingRefinement({});
  std::vector<Detection> none;
  det.detect(none);
  ASSERT_EQ(none.size(), plain.size());
  EXPECT_FLOAT_EQ(none.front().box.yaw, plain.front().box.yaw);
  EXPECT_FLOAT_EQ(none.front().box.bottom_center.x(), plain.front().box.bottom_center.x());
  det.setBoxFit({"Van"});
  std::vector<Detection> again;
  det.detect(again);
  ASSERT_EQ(again.size(), fitted.size());
  EXPECT_FLOAT_EQ(again.front().box.length, fitted.front().box.length);
  EXPECT_FLOAT_EQ(again.front().box.width, fitted.front().box.width);
  // configureFromModels puts the models' refinements back.
  det.configureFromModels();
  EXPECT_EQ(det.getHeadingRefinement(), std::vector<std::string>{"Van"});

  // A model asking for the centre refinement, or for none.
  van.metadata.refinement = ModelRefinement{BoxRefinement::kCentre, BoxSizePrior()};
  det.setModels({van});
  EXPECT_EQ(det.getCentreRefinement(), std::vector<std::string>{"Van"});
  EXPECT_TRUE(det.getBoxFit().empty());
  EXPECT_TRUE(det.getHeadingRefinement().empty());
  van.metadata.refinement = ModelRefinement{BoxRefinement::kHeading, BoxSizePrior()};
  det.setModels({van});
  EXPECT_EQ(det.getHeadingRefinement(), std::vector<std::string>{"Van"});
  EXPECT_TRUE(det.getCentreRefinement().empty());
  // An explicit box fit of a class with no prior (its model has none, no KITTI convention) is
  // left as it is.
  det.setHeadingRefinement({});
  det.setBoxFit({"Van"});
  std::vector<Detection> no_prior;
  det.detect(no_prior);
  ASSERT_EQ(no_prior.size(), plain.size());
  EXPECT_FLOAT_EQ(no_prior.front().box.length, plain.front().box.length);
  EXPECT_FLOAT_EQ(no_prior.front().box.yaw, plain.front().box.yaw);
}
