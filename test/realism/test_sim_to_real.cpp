// SimToRealStatistics and its classifier: AUC against a pairwise reference, logistic regression
// against its optimality conditions and a known model, frame statistics of constructed clouds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcl_vote3deep/evaluation/area_under_roc_curve.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/realism/logistic_regression.h"
#include "pcl_vote3deep/realism/sim_to_real_statistics.h"
#include "pcl_vote3deep/simulation/sim_random.h"

using namespace pcl_vote3deep;

namespace {

// Reference: the fraction of (positive, negative) pairs ordered correctly, ties half.
double pairwiseAuc(const std::vector<double>& s, const std::vector<int>& y) {
  double good = 0, pairs = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      if (y[i] == 1 && y[j] == 0) {
        pairs += 1;
        good += s[i] > s[j] ? 1.0 : (s[i] == s[j] ? 0.5 : 0.0);
      }
  return good / pairs;
}

}  // namespace

TEST(AreaUnderRocCurve, MatchesPairwiseReferenceWithTies) {
  SimRandom rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = rng.uniformInt(2, 300);
    std::vector<double> s(n);
    std::vector<int> y(n);
    for (int i = 0; i < n; ++i) {
      y[i] = rng.bernoulli(0.4) ? 1 : 0;
      // Coarse scores: many ties.
      s[i] = std::floor((rng.uniform() + 0.3 * y[i]) * (trial % 2 ? 8.0 : 1000.0));
    }
    y[0] = 1;
    y[1] = 0;
    EXPECT_NEAR(areaUnderRocCurve(s, y), pairwiseAuc(s, y), 1e-12) << "trial " << trial;
  }
  EXPECT_DOUBLE_EQ(areaUnderRocCurve({1, 2, 3, 4}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(areaUnderRocCurve({1, 2, 3, 4}, {1, 1, 0, 0}), 0.0);
  EXPECT_THROW(areaUnderRocCurve({1, 2}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(areaUnderRocCurve({1, 2}, {1}), std::invalid_argument);
}

TEST(LogisticRegression, UnpenalisedFitSatisfiesTheScoreEquationsAndRecoversTheModel) {
  SimRandom rng(11);
  const int n = 20000, d = 3;
  const double w_true[d] = {1.5, -0.7, 0.0}, b_true = -0.4;
  Eigen::MatrixXd X(n, d);
  std::vector<int> y(n);
  for (int i = 0; i < n; ++i) {
    double eta = b_true;
    for (int j = 0; j < d; ++j) {
      X(i, j) = rng.normal() * (j + 1) + 2.0 * j;  // different scales and offsets
      eta += w_true[j] * X(i, j);
    }
    y[i] = rng.uniform() < 1.0 / (1.0 + std::exp(-eta)) ? 1 : 0;
  }
  LogisticRegression lr;
  lr.setL2(0.0);
  lr.fit(X, y);
  // Score equations of the maximum-likelihood fit: sum (p - y) = 0 and sum (p - y) x_j = 0,
  // written out directly from the original-units weights.
  const Eigen::VectorXd w = lr.weights();
  double g0 = 0, g[d] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    double eta = lr.intercept();
    for (int j = 0; j < d; ++j) eta += w[j] * X(i, j);
    const double r = 1.0 / (1.0 + std::exp(-eta)) - y[i];
    g0 += r;
    for (int j = 0; j < d; ++j) g[j] += r * X(i, j);
  }
  EXPECT_NEAR(g0 / n, 0.0, 1e-9);
  for (int j = 0; j < d; ++j) EXPECT_NEAR(g[j] / n, 0.0, 1e-8) << j;
  for (int j = 0; j < d; ++j) EXPECT_NEAR(w[j], w_true[j], 0.08) << j;
  EXPECT_NEAR(lr.intercept(), b_true, 0.15);
  // predict() agrees with the weights.
  const Eigen::VectorXd p = lr.predict(X.topRows(5));
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(p[i], 1.0 / (1.0 + std::exp(-(lr.intercept() + X.row(i).dot(w)))), 1e-12);
}

TEST(LogisticRegression, ConstantColumnsAndBadInput) {
  Eigen::MatrixXd X(4, 2);
  X << 1, 0, 1, 1, 1, 2, 1, 3;
  LogisticRegression lr;
  lr.fit(X, {0, 1, 0, 1});
  EXPECT_EQ(lr.weights()[0], 0.0);
  EXPECT_THROW(lr.fit(X, {0, 1, 2, 1}), std::invalid_argument);
  EXPECT_THROW(lr.fit(X, {0, 1}), std::invalid_argument);
  EXPECT_THROW(lr.setL2(-1), std::invalid_argument);
  LogisticRegression unfitted;
  EXPECT_THROW(unfitted.predict(X), std::logic_error);
}

namespace {

CellSample randomCell(SimRandom& rng, double shift) {
  CellSample c;
  c.features[0] = 1.0f;
  for (int k = 1; k < 6; ++k) c.features[k] = static_cast<float>(rng.uniform());
  c.features[1] = static_cast<float>(std::clamp(rng.normal(0.3 + shift, 0.1), 0.0, 1.0));
  c.height = static_cast<float>(rng.uniform(0.3, 3.0));
  c.range = static_cast<float>(rng.uniform(2.0, 40.0));
  return c;
}

}  // namespace

TEST(SimToRealStatistics, ClassifierAucIsHalfForOneDistributionAndHighForShiftedOnes) {
  SimRandom rng(21);
  std::vector<CellSample> a, b, c;
  for (int i = 0; i < 6000; ++i) {
    a.push_back(randomCell(rng, 0.0));
    b.push_back(randomCell(rng, 0.0));
    c.push_back(randomCell(rng, 0.15));
  }
  const SimToRealStatistics stats;
  int train = 0, test = 0;
  const double same = stats.classifierAuc(a, b, 1, &train, &test);
  EXPECT_NEAR(same, 0.5, 0.03);
  EXPECT_EQ(train + test, 12000);
  EXPECT_EQ(train, 6000);
  // Shift of 1.5 sigma in one feature: AUC = Phi(1.5 / sqrt 2) = 0.856.
  EXPECT_NEAR(stats.classifierAuc(c, a, 1), 0.856, 0.03);
  EXPECT_EQ(stats.classifierAuc(c, a, 7), stats.classifierAuc(c, a, 7));  // fixed seed
}

TEST(SimToRealStatistics, FrameFiguresOfAConstructedScan) {
  // A full ring of ground at 5-60 m (reflectance 0.02 or 0.3) and a wall section at 10 m.
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::size_t far = 0, dark = 0;
  double sum = 0, sq = 0;
  for (int a = 0; a < 720; ++a)
    for (int r = 0; r < 12; ++r) {
      const double az = a * M_PI / 360.0, range = 5.0 + 5.0 * r;
      pcl::PointXYZI p;
      p.x = static_cast<float>(range * std::cos(az));
      p.y = static_cast<float>(range * std::sin(az));
      p.z = -1.73f;
      p.intensity = (a + r) % 4 == 0 ? 0.02f : 0.3f;
      cloud.push_back(p);
    }
  for (int i = 0; i < 50; ++i)
    for (int k = 0; k < 20; ++k) {  // wall x = 10, y in [0, 5), z in [-1, 1)
      pcl::PointXYZI p;
      p.x = 10.05f;
      p.y = 0.1f * i + 0.05f;
      p.z = -1.0f + 0.1f * k + 0.05f;
      p.intensity = 0.5f;
      cloud.push_back(p);
    }
  for (const auto& p : cloud) {
    far += p.x * p.x + p.y * p.y > 1600.0f;
    dark += p.intensity < 0.05f;
    sum += p.intensity;
    sq += static_cast<double>(p.intensity) * p.intensity;
  }
  const SimToRealStatistics stats;
  ASSERT_TRUE(stats.isFullScan(cloud));
  const SimToRealFrame f = stats.compute(cloud, {}, KittiCalibration());
  EXPECT_TRUE(f.full_scan);
  EXPECT_EQ(f.points, cloud.size());
  EXPECT_EQ(f.far_points, far);
  EXPECT_EQ(f.dark_points, dark);
  EXPECT_EQ(f.ground_points, 720u * 12u);
  // Wall: 25 x 10 cells of 0.2 m with 4 points each; the cells at least 0.3 m above the ground
  // (z >= -1.43) within 40 m: all of them.
  ASSERT_EQ(f.cells_above_ground.size(), 250u);
  for (const auto& c : f.cells_above_ground) {
    EXPECT_FLOAT_EQ(c.features[1], 0.5f);
    EXPECT_NEAR(c.features[4], 1.0, 1e-5);  // a flat 2x2 grid of points: planar
    EXPECT_GE(c.range, 10.0f);
    EXPECT_LE(c.range, std::hypot(10.05f, 5.0f));
    EXPECT_GT(c.height, 0.8f);
  }
  const SimToRealSummary s = stats.summarize({f});
  EXPECT_NEAR(s.dark_fraction, static_cast<double>(dark) / cloud.size(), 1e-12);
  EXPECT_NEAR(s.far_fraction, static_cast<double>(far) / cloud.size(), 1e-12);
  const double mean = sum / cloud.size();
  EXPECT_NEAR(s.reflectance_std, std::sqrt(sq / cloud.size() - mean * mean), 1e-6);
  EXPECT_NEAR(s.points_per_cell, static_cast<double>(cloud.size()) / f.cells, 1e-12);
  EXPECT_DOUBLE_EQ(s.planar_histogram[9], 1.0);
  EXPECT_DOUBLE_EQ(s.mean_reflectance_histogram[5], 1.0);

  // A camera-view crop (|azimuth| < 45 deg) is not a full scan: its cars count, its frame
  // figures do not.
  pcl::PointCloud<pcl::PointXYZI> crop;
  for (const auto& p : cloud)
    if (p.x > std::abs(p.y)) crop.push_back(p);
  const SimToRealFrame g = stats.compute(crop, {}, KittiCalibration());
  EXPECT_FALSE(g.full_scan);
  const SimToRealSummary s2 = stats.summarize({f, g});
  EXPECT_EQ(s2.full_frames, 1);
  EXPECT_DOUBLE_EQ(s2.cells_per_frame, static_cast<double>(f.cells));
}

TEST(SimToRealStatistics, TurnedCarsAreCountedFromEveryCarLabel) {
  // Headings in the rectified camera frame; a quarter turn or a half turn from an axis is on an
  // axis.  Occlusion, truncation and range do not matter; other types are not cars.
  const double deg = kPi / 180.0;
  const double ry[] = {0.0,
                       5 * deg,
                       -8.9 * deg,
                       9.1 * deg,
                       0.5 * kPi + 20 * deg,
                       kPi - 3 * deg,
                       -0.5 * kPi - 44 * deg,
                       45 * deg};
  std::vector<KittiObject> labels;
  for (double r : ry) {
    KittiObject o;
    o.type = "Car";
    o.rotation_y = static_cast<float>(r);
    o.occlusion = 3;
    o.location = Eigen::Vector3f(0.0f, 1.5f, 90.0f);
    o.height = 1.5f, o.width = 1.6f, o.length = 3.9f;
    labels.push_back(o);
  }
  labels.push_back(labels[4]);
  labels.back().type = "Van";
  const SimToRealStatistics stats;
  pcl::PointCloud<pcl::PointXYZI> empty;
  const SimToRealFrame f = stats.compute(empty, labels, KittiCalibration());
  EXPECT_EQ(f.cars_labelled, 8);
  EXPECT_EQ(f.cars_turned, 4);        // 9.1, 20, 44 and 45 degrees
  EXPECT_TRUE(f.car_points.empty());  // 90 m: outside the car-points window
  const SimToRealSummary s = stats.summarize({f, f});
  EXPECT_EQ(s.cars_labelled, 16);
  EXPECT_DOUBLE_EQ(s.cars_turned_fraction, 0.5);
  EXPECT_NEAR(axisOffset(-0.5 * kPi - 44 * deg), 44 * deg, 1e-12);
  EXPECT_NEAR(axisOffset(3 * kPi + 10 * deg), 10 * deg, 1e-12);
}

// A relative gap against a second side of 0 is undefined: never within target, and the table says
// so instead of printing a number (the JSON writes it as null).
TEST(SimToRealComparison, GapAgainstZeroIsUndefined) {
  SimToRealComparison c;
  SimToRealRow row;
  row.quantity = "cars turned";
  row.kind = "relative";
  row.simulated = 0.28;
  row.real = 0.0;
  row.value = std::numeric_limits<double>::infinity();
  row.target = 0.30;
  c.rows.push_back(row);
  EXPECT_FALSE(c.rows[0].within());
  const std::string table = simToRealMarkdownTable(c, SimToRealSummary{}, SimToRealSummary{});
  EXPECT_NE(
      table.find("| cars turned | 0.2800 | 0.0000 | undefined (second is 0) | ±30 % | **no** |"),
      std::string::npos)
      << table;
}

// Far cars' cabin share: per car at 30-60 m with enough returns, those above 60 % of the box
// height over all of its returns, averaged over the cars; returns below the bottom clearance and
// cars outside the window or with too few returns do not count.
TEST(SimToRealStatistics, FarCarCabinShare) {
  const KittiCalibration calib;  // identity: velodyne = rectified coordinates
  auto car = [](float x) {
    KittiObject o;
    o.type = "Car";
    o.location = Eigen::Vector3f(x, 0.0f, 0.0f);
    o.height = 1.5f, o.width = 1.6f, o.length = 3.9f;
    return o;
  };
  const std::vector<KittiObject> labels = {car(40.0f), car(50.0f), car(15.0f)};
  pcl::PointCloud<pcl::PointXYZI> cloud;
  // Points at fractions (s, t, u) of the box's edges from its corner 0.
  auto fill = [&](const KittiObject& o, int n, float u) {
    const Eigen::Matrix<double, 3, 8> c = calib.boxCornersVelodyne(o);
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) / n, t = 0.5;
      const Eigen::Vector3d p = c.col(0) + s * (c.col(1) - c.col(0)) + t * (c.col(3) - c.col(0)) +
                                u * (c.col(4) - c.col(0));
      pcl::PointXYZI q;
      q.x = static_cast<float>(p.x()), q.y = static_cast<float>(p.y()),
      q.z = static_cast<float>(p.z()), q.intensity = 0.1f;
      cloud.push_back(q);
    }
  };
  fill(labels[0], 30, 0.3f);  // body
  fill(labels[0], 10, 0.8f);  // cabin
  fill(labels[0], 5, 0.05f);  // below the bottom clearance (0.2 m): not counted
  fill(labels[1], 4, 0.8f);   // too few returns: not counted
  fill(labels[2], 50, 0.8f);  // 15 m: outside the far window
  const SimToRealStatistics stats;
  const SimToRealFrame f = stats.compute(cloud, labels, calib);
  ASSERT_EQ(f.far_car_cabin_shares.size(), 1u);
  EXPECT_FLOAT_EQ(f.far_car_cabin_shares[0], 10.0f / 40.0f);
  SimToRealFrame g = f;
  g.far_car_cabin_shares = {0.0f, 0.5f};
  const SimToRealSummary s = stats.summarize({f, g});
  EXPECT_EQ(s.far_cars, 3);
  EXPECT_NEAR(s.far_car_cabin_share, (0.25 + 0.0 + 0.5) / 3.0, 1e-7);
}

// ---- the simulator's main figures against the real frames in data/ ----------------------------
//
// The shipped defaults, frames 0-19 of seeds 1-4, against the 17 real frames (kitti_sample +
// kitti_extra; 15 full scans).  Everything is deterministic (seeded scenes, noise, RANSAC and
// classifier draw), so these bounds cannot flake; they sit a little outside what the defaults
// reach (docs/simulation.md, "Realism: what the detector sees") so that a change which moves the
// simulator back towards the defaults before the sim-to-real work (that table's "simulated
// before" column) fails.

#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"

TEST(SimToRealComparison, DefaultSimulatorStaysCloseToTheRealFrames) {
  const SimToRealStatistics stats;
  std::vector<SimToRealFrame> real_frames, sim_frames;
  for (const char* set : {"kitti_sample", "kitti_extra"}) {
    const FrameSource src(std::string(VOTE3DEEP_DATA_DIR) + "/" + set);
    for (const std::string& id : src.ids()) {
      pcl::PointCloud<pcl::PointXYZI> cloud;
      src.loadCloud(id, cloud);
      real_frames.push_back(
          stats.compute(cloud, src.loadLabels(id).value(), src.loadCalibration(id).value()));
    }
  }
  const FrameSimulator sim(SimulationConfig(), defaultKittiCalibration());
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    for (int i = 0; i < 20; ++i) {
      const SimulatedFrame f = sim.simulate(seed, i);
      sim_frames.push_back(stats.compute(f.cloud, f.labels, sim.calibration()));
    }
  const SimToRealSummary real = stats.summarize(real_frames),
                         simulated = stats.summarize(sim_frames);
  ASSERT_EQ(real.full_frames, 15);
  ASSERT_EQ(simulated.full_frames, 80);
  // The car row rests on 4 real cars (6.8, 7.3, 13.5 and 17.2 m) and ~160 simulated ones here.
  // Its median jumps with the sample (per-car counts are bimodal: broadside or end-on; per-seed
  // figures in docs/simulation.md), so its bound guards against gross regressions only.  The
  // pose-controlled check is HybridFrame.SimulatedCarInPlaceOfARealCarGetsAsManyPoints.
  EXPECT_EQ(real.cars, 4);
  EXPECT_GE(simulated.cars, 100);
  const SimToRealComparison c = stats.compare(simulated, real, 1);
  RecordProperty("sim_to_real_table", simToRealMarkdownTable(c, simulated, real));
  // Regression bounds, row by row (relative gaps as fractions, TV and AUC absolute).
  // The cabin row (8th) guards against the gross mismatch only: the two real sets differ by
  // 44 % from each other on it (docs/simulation.md, "Car cabins").
  const double bound[] = {0.15, 0.15, 0.15, 0.40, 0.30, 0.15, 0.45,
                          0.25, 0.35, 0.09, 0.08, 0.08, 0.63};
  ASSERT_EQ(c.rows.size(), sizeof bound / sizeof bound[0]);
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const SimToRealRow& r = c.rows[i];
    const double v = r.kind == "relative" ? std::abs(r.value) : r.value;
    EXPECT_LE(v, bound[i]) << r.quantity << ": simulated " << r.simulated << ", real " << r.real;
  }
}

// Dark car paint (object_factory.cpp, kDarkPaintShare): KITTI cars within 40 m with >= 30
// points in their box have on average 57 % of those points below reflectance 0.05 (11 cars in
// kitti_sample + kitti_extra).  The defaults give ~38 % (the share is held down by the
// classifier AUC, docs/simulation.md: sensor model, "Dark car paint"), so the band is
// 0.30-0.75: it fails if the dark paints go, or if cars turn darker than real ones.  The points
// are those the scan attributes to each car (seed 11, frames 0-5).
TEST(SimToRealComparison, SimulatedCarsAreAboutAsDarkAsRealOnes) {
  const FrameSimulator sim(SimulationConfig(), defaultKittiCalibration());
  double dark_sum = 0.0;
  int cars = 0;
  for (int i = 0; i < 6; ++i) {
    Scene scene;
    SimulatedScan scan;
    sim.simulate(11, i, scene, scan);
    std::vector<int> points(scene.objects.size(), 0), dark(scene.objects.size(), 0);
    for (std::size_t k = 0; k < scan.cloud.size(); ++k) {
      const int o = scan.point_object[k];
      if (o < 0 || static_cast<std::size_t>(o) >= scene.objects.size()) continue;
      ++points[o];
      if (scan.cloud[k].intensity < 0.05f) ++dark[o];
    }
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      if (scene.objects[o].object_class != ObjectClass::Car || points[o] < 30) continue;
      if (scene.objects[o].position.head<2>().norm() > 40.0f) continue;
      dark_sum += static_cast<double>(dark[o]) / points[o];
      ++cars;
    }
  }
  ASSERT_GE(cars, 15);
  const double dark_fraction = dark_sum / cars;
  std::printf("%d cars, mean dark fraction %.3f (real 0.566)\n", cars, dark_fraction);
  EXPECT_GE(dark_fraction, 0.30);
  EXPECT_LE(dark_fraction, 0.75);
}
