// refineHeading: the L-shape closeness fit recovers the heading of box outlines seen from a
// sensor, and the detector applies it only to the classes it is asked to.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/detection_test_support.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/geometry/angle.h"

using namespace pcl_vote3deep;

namespace {
/// The outline a sensor at the origin sees of an l x w rectangle centred at c with heading h:
/// points every `spacing` m along the (one or two) sides facing the origin, with Gaussian noise.
std::vector<Eigen::Vector2f> visibleOutline(const Eigen::Vector2f& c, float l, float w, double h,
                                            float spacing, float noise, std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, noise);
  const Eigen::Vector2f e1(std::cos(h), std::sin(h)), e2(-std::sin(h), std::cos(h));
  std::vector<Eigen::Vector2f> out;
  // Side k: outward normal and half extents (along the normal, along the side).
  const Eigen::Vector2f normals[4] = {e1, -e1, e2, -e2};
  const float half_n[4] = {0.5f * l, 0.5f * l, 0.5f * w, 0.5f * w};
  const float half_t[4] = {0.5f * w, 0.5f * w, 0.5f * l, 0.5f * l};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2f mid = c + half_n[k] * normals[k];
    if (normals[k].dot(-mid) <= 0.0f) continue;  // faces away from the sensor
    const Eigen::Vector2f t(-normals[k].y(), normals[k].x());
    for (float s = -half_t[k]; s <= half_t[k]; s += spacing)
      out.push_back(mid + s * t + Eigen::Vector2f(n(rng), n(rng)));
  }
  return out;
}
}  // namespace

TEST(HeadingRefinement, RecoversTheHeadingOfNoisyOutlines) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-0.38, 0.38), ang(0.0, kTwoPi), dist(6.0, 35.0),
      bin(0.0, kPi);
  HeadingSearch search;
  search.half_width = kPi / 8;  // 4 bins over a half turn
  double worst = 0.0;
  int within_3deg = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double start = bin(rng), truth = start + off(rng);
    const double r = dist(rng), a = ang(rng);
    const Eigen::Vector2f c(static_cast<float>(r * std::cos(a)),
                            static_cast<float>(r * std::sin(a)));
    const auto pts = visibleOutline(c, 4.2f, 1.7f, truth, 0.1f, 0.03f, rng);
    const double got = refineHeading(pts, start, search);
    EXPECT_LE(std::abs(got - start), search.half_width + 1e-9);
    // Only the axis is observable: compare modulo a quarter turn (a rectangle's sides).
    const double err = std::abs(std::remainder(got - truth, 0.5 * kPi));
    worst = std::max(worst, err);
    within_3deg += err < 0.05 ? 1 : 0;
    EXPECT_LT(err, 0.1) << "trial " << trial << " truth " << truth << " start " << start;
  }
  // Nearly every outline within 3 deg (one seen almost end-on may miss by a little more); the
  // noise is not a no-op.
  EXPECT_GE(within_3deg, 195);
  EXPECT_GT(worst, 0.0);
}

TEST(HeadingRefinement, IsTheBestHeadingOfTheSearchGrid) {
  std::mt19937 rng(3);
  const auto pts = visibleOutline(Eigen::Vector2f(15.0f, 4.0f), 4.0f, 1.6f, 0.6, 0.15f, 0.05f, rng);
  HeadingSearch search;
  search.half_width = 0.4;
  search.step = 0.01;
  const double got = refineHeading(pts, 0.5, search);
  const double best = headingCloseness(pts, got, search.min_distance);
  for (int i = -40; i <= 40; ++i)
    EXPECT_LE(headingCloseness(pts, 0.5 + 0.01 * i, search.min_distance), best + 1e-9) << i;
}

TEST(HeadingRefinement, DegenerateInputsAndArguments) {
  std::mt19937 rng(1);
  auto pts = visibleOutline(Eigen::Vector2f(10.0f, 0.0f), 4.0f, 1.6f, 0.3, 0.1f, 0.0f, rng);
  HeadingSearch search;
  search.half_width = 0.4;
  const double clean = refineHeading(pts, 0.0, search);
  EXPECT_GT(std::abs(clean), 0.2);
  // Non-finite points are skipped: same answer.
  pts.emplace_back(std::nanf(""), 1.0f);
  pts.emplace_back(INFINITY, 0.0f);
  EXPECT_DOUBLE_EQ(refineHeading(pts, 0.0, search), clean);
  // Too few points, a zero-width search, a non-finite heading: unchanged.
  const std::vector<Eigen::Vector2f> few(pts.begin(), pts.begin() + 3);
  EXPECT_DOUBLE_EQ(refineHeading(few, 0.1, search), 0.1);
  HeadingSearch none = search;
  none.half_width = 0.0;
  EXPECT_DOUBLE_EQ(refineHeading(pts, 0.1, none), 0.1);
  EXPECT_TRUE(std::isnan(refineHeading(pts, std::nan(""), search)));
  EXPECT_EQ(headingCloseness({}, 0.0, 0.01), 0.0);
  HeadingSearch bad = search;
  bad.half_width = -1.0;
  EXPECT_THROW(refineHeading(pts, 0.0, bad), std::invalid_argument);
  bad = search;
  bad.step = 0.0;
  EXPECT_THROW(refineHeading(pts, 0.0, bad), std::invalid_argument);
  bad = search;
  bad.half_width = 1e9;
  EXPECT_THROW(refineHeading(pts, 0.0, bad), std::invalid_argument);
}

// End to end: a car turned 0.25 rad off bin 0 of 4 is reported at the bin's heading without
// refinement and at its own with it; classes not listed keep their bin headings.
TEST(Vote3DeepDetector, HeadingRefinementFitsListedClassesOnly) {
  const float truth_yaw = 0.25f;
  const OrientedBox truth =
      OrientedBox::fromCenter(Eigen::Vector3f(12.0f, -3.0f, -0.9f), 4.0f, 1.6f, 1.4f, truth_yaw);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*cloud, truth);
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 200.0f), cloud);
  std::vector<Detection> plain, refined, other;
  det.detect(plain);
  ASSERT_FALSE(plain.empty());
  EXPECT_NEAR(plain.front().box.yaw, 0.0f, 1e-6);
  det.setHeadingRefinement({"Car"});
  det.detect(refined);
  ASSERT_EQ(refined.size(), plain.size());
  EXPECT_NEAR(refined.front().box.yaw, truth_yaw, 0.035f);
  EXPECT_FLOAT_EQ(refined.front().score, plain.front().score);
  EXPECT_GT(bevOverlap(refined.front().box, truth), bevOverlap(plain.front().box, truth));
  // A class without a model is refused (issue 37 row 4); an empty list leaves the boxes.
  EXPECT_THROW(det.setHeadingRefinement({"Cyclist"}), std::invalid_argument);
  det.setHeadingRefinement({});
  det.detect(other);
  ASSERT_EQ(other.size(), plain.size());
  EXPECT_FLOAT_EQ(other.front().box.yaw, plain.front().box.yaw);
  EXPECT_THROW(det.setHeadingRefinement({"Car"}, -1.0f), std::invalid_argument);
  EXPECT_THROW(det.setHeadingRefinement({"Car"}, 0.2f, NAN), std::invalid_argument);
}

namespace {
/// The plain reference of principalAxis: the direction of least mean squared spread across it,
/// by exhaustive search over a half turn in 0.002 deg steps, and its elongation sqrt(spread along
/// / spread across) there.
PrincipalAxis bruteForcePrincipalAxis(const std::vector<Eigen::Vector2f>& pts) {
  double mx = 0.0, my = 0.0;
  for (const Eigen::Vector2f& p : pts) {
    mx += p.x();
    my += p.y();
  }
  mx /= static_cast<double>(pts.size());
  my /= static_cast<double>(pts.size());
  PrincipalAxis best;
  double best_across = std::numeric_limits<double>::infinity();
  const int steps = 90000;
  for (int i = 0; i < steps; ++i) {
    const double t = -0.5 * kPi + kPi * i / steps;
    double along = 0.0, across = 0.0;
    for (const Eigen::Vector2f& p : pts) {
      const double dx = p.x() - mx, dy = p.y() - my;
      const double u = std::cos(t) * dx + std::sin(t) * dy,
                   v = -std::sin(t) * dx + std::cos(t) * dy;
      along += u * u;
      across += v * v;
    }
    if (across < best_across) {
      best_across = across;
      best.direction = t;
      best.elongation = std::sqrt(along / across);
      best.spread = std::sqrt(along / static_cast<double>(pts.size()));
    }
  }
  return best;
}

/// A bicycle seen from a sensor at the origin: points along its length (its frame and wheels, a
/// line `length` m long through `centre` at `heading`) with Gaussian noise, `spacing` m apart.
std::vector<Eigen::Vector2f> bicycleLine(const Eigen::Vector2f& centre, double heading,
                                         float length, float spacing, float noise,
                                         std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, noise);
  const Eigen::Vector2f e(static_cast<float>(std::cos(heading)),
                          static_cast<float>(std::sin(heading)));
  std::vector<Eigen::Vector2f> out;
  for (float s = -0.5f * length; s <= 0.5f * length; s += spacing)
    out.push_back(centre + s * e + Eigen::Vector2f(n(rng), n(rng)));
  return out;
}
}  // namespace

// The closed-form principal axis against the exhaustive search on random anisotropic sets of 3 to
// 200 points: the same axis (modulo a half turn) and elongation.
TEST(PrincipalAxisHeading, MatchesAnExhaustiveSearchOnRandomSets) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> count(3, 200);
  std::uniform_real_distribution<double> ang(-kPi, kPi), spread(0.02, 1.5), pos(-30.0, 30.0);
  std::normal_distribution<double> unit(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = count(rng);
    const double t = ang(rng), a = spread(rng), b = spread(rng);
    const double cx = pos(rng), cy = pos(rng);
    std::vector<Eigen::Vector2f> pts;
    for (int i = 0; i < n; ++i) {
      const double u = a * unit(rng), v = b * unit(rng);
      pts.emplace_back(static_cast<float>(cx + std::cos(t) * u - std::sin(t) * v),
                       static_cast<float>(cy + std::sin(t) * u + std::cos(t) * v));
    }
    const PrincipalAxis got = principalAxis(pts), ref = bruteForcePrincipalAxis(pts);
    EXPECT_GT(got.direction, -0.5 * kPi - 1e-12);
    EXPECT_LE(got.direction, 0.5 * kPi + 1e-12);
    EXPECT_NEAR(got.elongation, ref.elongation, 1e-3 * ref.elongation) << "trial " << trial;
    EXPECT_NEAR(got.spread, ref.spread, 1e-4 * ref.spread) << "trial " << trial;
    // The axis is defined only where the set is not nearly isotropic.
    if (ref.elongation < 1.05) continue;
    ++compared;
    EXPECT_LT(std::abs(std::remainder(got.direction - ref.direction, kPi)), 2e-4)
        << "trial " << trial << " elongation " << ref.elongation;
  }
  EXPECT_GE(compared, 50);
}

// Bicycles seen side-on or obliquely at random headings, ranges and sensor positions: the heading
// within 3 deg of the bicycle's axis, on the input heading's side of the half turn (no flip).
TEST(PrincipalAxisHeading, RecoversThinObjectsAtAnyHeading) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-kPi, kPi), start(0.0, kPi), dist(5.0, 30.0);
  int recovered = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double truth = ang(rng), r = dist(rng), a = ang(rng), bin = start(rng);
    const Eigen::Vector2f c(static_cast<float>(r * std::cos(a)),
                            static_cast<float>(r * std::sin(a)));
    const auto pts = bicycleLine(c, truth, 1.7f, 0.05f, 0.03f, rng);
    const double got = principalAxisHeading(pts, bin, PrincipalAxisSearch());
    EXPECT_LE(std::abs(got - bin), 0.5 * kPi + 1e-9);
    const double err = std::abs(std::remainder(got - truth, kPi));
    recovered += err < 0.05 ? 1 : 0;
    EXPECT_LT(err, 0.1) << "trial " << trial;
  }
  EXPECT_GE(recovered, 195);
}

// The gate against the reference's elongation: a set at least min_elongation elongated gets its
// axis, one less elongated keeps the heading (sets within 2 % of the gate are skipped).
TEST(PrincipalAxisHeading, KeepsTheHeadingOfCompactSets) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ratio(1.0, 5.0), ang(-kPi, kPi);
  std::normal_distribution<double> unit(0.0, 1.0);
  const PrincipalAxisSearch search;  // min_elongation 2.5
  int kept = 0, turned = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const double t = ang(rng), k = ratio(rng);
    std::vector<Eigen::Vector2f> pts;
    for (int i = 0; i < 80; ++i) {
      const double u = 0.3 * k * unit(rng), v = 0.3 * unit(rng);
      pts.emplace_back(static_cast<float>(std::cos(t) * u - std::sin(t) * v),
                       static_cast<float>(std::sin(t) * u + std::cos(t) * v));
    }
    const PrincipalAxis ref = bruteForcePrincipalAxis(pts);
    if (std::abs(ref.elongation / search.min_elongation - 1.0) < 0.02) continue;
    const double got = principalAxisHeading(pts, 0.3, search);
    if (ref.elongation < search.min_elongation) {
      EXPECT_DOUBLE_EQ(got, 0.3) << "trial " << trial;
      ++kept;
    } else {
      EXPECT_LT(std::abs(std::remainder(got - ref.direction, kPi)), 1e-3) << "trial " << trial;
      ++turned;
    }
  }
  EXPECT_GE(kept, 10);
  EXPECT_GE(turned, 10);
}

TEST(PrincipalAxisHeading, DegenerateInputsAndArguments) {
  std::mt19937 rng(2);
  auto pts = bicycleLine(Eigen::Vector2f(8.0f, 3.0f), 1.2, 1.7f, 0.1f, 0.02f, rng);
  const PrincipalAxisSearch search;
  const double clean = principalAxisHeading(pts, 0.0, search);
  EXPECT_NEAR(clean, 1.2, 0.05);
  // From a heading on the other side of the half turn: the same axis, not flipped.
  EXPECT_NEAR(principalAxisHeading(pts, 3.0, search), 1.2 + kPi, 0.05);
  // Non-finite points are skipped.
  pts.emplace_back(std::nanf(""), 1.0f);
  pts.emplace_back(INFINITY, 0.0f);
  EXPECT_DOUBLE_EQ(principalAxisHeading(pts, 0.0, search), clean);
  // Too few points, coincident points, a non-finite heading: unchanged.
  const std::vector<Eigen::Vector2f> few(pts.begin(), pts.begin() + 5);
  EXPECT_DOUBLE_EQ(principalAxisHeading(few, 0.1, search), 0.1);
  const std::vector<Eigen::Vector2f> same(20, Eigen::Vector2f(3.0f, 4.0f));
  EXPECT_DOUBLE_EQ(principalAxisHeading(same, 0.1, search), 0.1);
  EXPECT_DOUBLE_EQ(principalAxis(same).elongation, 1.0);
  EXPECT_TRUE(std::isnan(principalAxisHeading(pts, std::nan(""), search)));
  EXPECT_DOUBLE_EQ(principalAxis({}).elongation, 1.0);
  // Collinear points: infinitely elongated, along their line.
  std::vector<Eigen::Vector2f> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(0.1f * i, 0.1f * i);
  EXPECT_TRUE(std::isinf(principalAxis(line).elongation));
  EXPECT_NEAR(principalAxisHeading(line, 0.0, search), 0.25 * kPi, 1e-6);
  // A line too short to tell (0.5 m: spread 0.14 m, under min_spread 0.2): unchanged; with
  // min_spread 0 its axis.
  const auto stub = bicycleLine(Eigen::Vector2f(8.0f, 3.0f), 1.2, 0.5f, 0.02f, 0.005f, rng);
  EXPECT_LT(principalAxis(stub).spread, search.min_spread);
  EXPECT_GT(principalAxis(stub).elongation, 10.0);
  EXPECT_DOUBLE_EQ(principalAxisHeading(stub, 0.1, search), 0.1);
  PrincipalAxisSearch any_spread = search;
  any_spread.min_spread = 0.0;
  EXPECT_NEAR(principalAxisHeading(stub, 0.1, any_spread), 1.2, 0.05);
  PrincipalAxisSearch bad = search;
  bad.min_spread = -0.1;
  EXPECT_THROW(principalAxisHeading(pts, 0.0, bad), std::invalid_argument);
  bad = search;
  bad.min_elongation = 0.5;
  EXPECT_THROW(principalAxisHeading(pts, 0.0, bad), std::invalid_argument);
  bad.min_elongation = NAN;
  EXPECT_THROW(principalAxisHeading(pts, 0.0, bad), std::invalid_argument);
}

// End to end: a thin object crossing a 1-bin model's only heading is reported at the bin's
// heading without the principal-axis heading and along itself with it (its model file asking for
// it); the score and the other refinements' lists are unchanged, the setter overrides.
TEST(Vote3DeepDetector, PrincipalAxisHeadingTurnsThinObjectsListedInTheModel) {
  const float truth_yaw = 1.2f;
  // A bicycle: a thin slab 1.7 m long from 0.3 to 0.9 m above the road, a rider above it.
  const Eigen::Vector3f centre(11.0f, 2.0f, -1.7f);
  const OrientedBox bike = OrientedBox::fromCenter(centre + Eigen::Vector3f(0.0f, 0.0f, 0.6f), 1.7f,
                                                   0.1f, 0.6f, truth_yaw);
  const OrientedBox rider = OrientedBox::fromCenter(centre + Eigen::Vector3f(0.0f, 0.0f, 1.3f),
                                                    0.4f, 0.4f, 0.8f, truth_yaw);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  test::addSolidBox(*cloud, bike);
  test::addSolidBox(*cloud, rider);
  Model cyclist = test::templateModel("Cyclist", 1.76f, 0.6f, 1.7f, 1, 1.0f);
  Vote3DeepDetector<pcl::PointXYZI> plain_det;
  test::useTemplateModel(plain_det, cyclist, cloud);
  EXPECT_TRUE(plain_det.getPrincipalAxisHeading().empty());
  std::vector<Detection> plain;
  plain_det.detect(plain);
  ASSERT_FALSE(plain.empty());
  EXPECT_NEAR(plain.front().box.yaw, 0.0f, 1e-6);

  cyclist.metadata.refinement =
      ModelRefinement{BoxRefinement::kCentre, BoxSizePrior(), HeadingMethod::kPrincipalAxis};
  Vote3DeepDetector<pcl::PointXYZI> det;
  test::useTemplateModel(det, cyclist, cloud);
  EXPECT_EQ(det.getPrincipalAxisHeading(), std::vector<std::string>{"Cyclist"});
  EXPECT_EQ(det.getCentreRefinement(), std::vector<std::string>{"Cyclist"});
  EXPECT_TRUE(det.getHeadingRefinement().empty());
  std::vector<Detection> turned;
  det.detect(turned);
  ASSERT_EQ(turned.size(), plain.size());
  EXPECT_FLOAT_EQ(turned.front().score, plain.front().score);
  EXPECT_LT(std::abs(std::remainder(turned.front().box.yaw - truth_yaw, kPi)), 0.05);
  // Turned about its own centre (the template's peak lies off the object's: no centre check).
  EXPECT_LT((turned.front().box.bottom_center - plain.front().box.bottom_center).head<2>().norm(),
            0.1f);
  // The setter wins: off, the bin heading again.
  det.setPrincipalAxisHeading({});
  std::vector<Detection> off;
  det.detect(off);
  ASSERT_EQ(off.size(), plain.size());
  EXPECT_NEAR(off.front().box.yaw, 0.0f, 1e-6);
  EXPECT_THROW(det.setPrincipalAxisHeading({"Car"}), std::invalid_argument);
  EXPECT_THROW(det.setPrincipalAxisHeading({"Cyclist"}, 0.2f, 0.3f, 0.1f), std::invalid_argument);
}
