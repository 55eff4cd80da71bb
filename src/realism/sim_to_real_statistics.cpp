// SimToRealStatistics: frame, car and cell statistics of simulated vs real frames (see the
// header).
#include "pcl_vote3deep/realism/sim_to_real_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/evaluation/area_under_roc_curve.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/realism/logistic_regression.h"
#include "pcl_vote3deep/realism/realism_statistics.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

bool SimToRealRow::within() const {
  if (kind == "relative") return std::abs(value) <= target;
  return value <= target;  // tv, auc
}

bool SimToRealStatistics::isFullScan(const pcl::PointCloud<pcl::PointXYZI>& cloud) const {
  int counts[36] = {0};
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const double az = std::atan2(static_cast<double>(p.y), static_cast<double>(p.x));  // -pi..pi
    const int s = std::clamp(static_cast<int>((az + kPi) / kTwoPi * 36.0), 0, 35);
    ++counts[s];
  }
  int covered = 0;
  for (int c : counts) covered += c >= 20;
  return covered >= params_.full_scan_min_coverage * 36.0f;
}

SimToRealFrame SimToRealStatistics::compute(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                            const std::vector<KittiObject>& labels,
                                            const KittiCalibration& calib) const {
  SimToRealFrame f;
  f.full_scan = isFullScan(cloud);
  f.points = cloud.size();

  // Cars in the range window, counted like RealismStatistics does (box grown by 0.1 m, points
  // 0.2 m above the box bottom).
  RealismParameters rp;
  rp.object_type = params_.car_type;
  const RealismStatistics counter(rp);
  const double turned = params_.car_turned_degrees * kPi / 180.0;
  std::vector<float> heights;
  for (const auto& label : labels) {
    if (label.type != params_.car_type) continue;
    ++f.cars_labelled;
    f.cars_turned += axisOffset(label.rotation_y) > turned;
    if (label.occlusion > params_.car_max_occlusion) continue;
    // A full scan sees a car the camera truncates; a camera-view crop cuts it.
    if (!f.full_scan && label.truncation > params_.car_max_truncation) continue;
    const Eigen::Vector3d bottom = calib.rectToVelodyne(label.location.cast<double>());
    const double range = std::hypot(bottom.x(), bottom.y());
    if (range >= params_.far_car_min_range && range <= params_.far_car_max_range) {
      heights.clear();
      const int n = counter.pointsInBox(cloud, label, calib, &heights);
      if (n >= params_.car_min_points) {
        const auto cabin = std::count_if(heights.begin(), heights.end(),
                                         [this](float h) { return h > params_.cabin_fraction; });
        f.far_car_cabin_shares.push_back(static_cast<float>(cabin) / static_cast<float>(n));
      }
    }
    if (range < params_.car_min_range || range > params_.car_max_range) continue;
    const int n = counter.pointsInBox(cloud, label, calib);
    if (n >= params_.car_min_points) f.car_points.push_back(n);
  }
  if (!f.full_scan) return f;

  BackgroundGroundPlane ground(params_.ground);
  ground.compute(cloud);
  const float far2 = params_.far_range * params_.far_range;
  for (const auto& p : cloud) {
    if (ground.isGround(p.getVector3fMap())) ++f.ground_points;
    if (p.x * p.x + p.y * p.y > far2) ++f.far_points;
    const double r = p.intensity;
    if (r < params_.dark_reflectance) ++f.dark_points;
    f.reflectance_sum += r;
    f.reflectance_sq_sum += r * r;
  }

  pcl::PointCloud<pcl::PointXYZI>::Ptr input(new pcl::PointCloud<pcl::PointXYZI>(cloud));
  VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(params_.cell_size);
  vfe.setInputCloud(input);
  pcl::PointCloud<VoxelFeature> cells;
  vfe.computeFeatureCloud(cells, VoxelFeatureLocation::Centroid);
  f.cells = cells.size();
  const float max2 = params_.cell_max_range * params_.cell_max_range;
  for (const auto& c : cells) {
    const float r2 = c.x * c.x + c.y * c.y;
    if (r2 > max2) continue;
    const float h = c.z - ground.localHeight(c.x, c.y);
    if (h < params_.cell_min_height) continue;
    CellSample s;
    s.features = {c.occupancy, c.intensity_mean, c.intensity_variance,
                  c.c_linear,  c.c_planar,       c.c_scatter};
    s.height = h;
    s.range = std::sqrt(r2);
    f.cells_above_ground.push_back(s);
  }
  return f;
}

namespace {

std::vector<double> histogram(const std::vector<CellSample>& cells, int channel, int bins) {
  std::vector<double> h(static_cast<std::size_t>(std::max(1, bins)), 0.0);
  for (const auto& c : cells) {
    const float v = std::clamp(c.features[static_cast<std::size_t>(channel)], 0.0f, 1.0f);
    h[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(v * bins)))] += 1.0;
  }
  if (!cells.empty())
    for (double& v : h) v /= static_cast<double>(cells.size());
  return h;
}

}  // namespace

SimToRealSummary SimToRealStatistics::summarize(const std::vector<SimToRealFrame>& frames) const {
  SimToRealSummary s;
  s.frames = static_cast<int>(frames.size());
  double points = 0, cells = 0, ground = 0, far = 0, dark = 0, rsum = 0, rsq = 0;
  std::vector<int> cars;
  int turned = 0;
  double cabin_sum = 0;
  for (const auto& f : frames) {
    cars.insert(cars.end(), f.car_points.begin(), f.car_points.end());
    s.far_cars += static_cast<int>(f.far_car_cabin_shares.size());
    for (float c : f.far_car_cabin_shares) cabin_sum += c;
    s.cars_labelled += f.cars_labelled;
    turned += f.cars_turned;
    if (!f.full_scan) continue;
    ++s.full_frames;
    points += static_cast<double>(f.points);
    cells += static_cast<double>(f.cells);
    ground += static_cast<double>(f.ground_points);
    far += static_cast<double>(f.far_points);
    dark += static_cast<double>(f.dark_points);
    rsum += f.reflectance_sum;
    rsq += f.reflectance_sq_sum;
    s.cells.insert(s.cells.end(), f.cells_above_ground.begin(), f.cells_above_ground.end());
  }
  if (s.full_frames > 0) {
    s.cells_per_frame = cells / s.full_frames;
    s.points_per_frame = points / s.full_frames;
  }
  if (cells > 0) s.points_per_cell = points / cells;
  if (points > 0) {
    s.ground_fraction = ground / points;
    s.far_fraction = far / points;
    s.dark_fraction = dark / points;
    const double mean = rsum / points;
    s.reflectance_std = std::sqrt(std::max(0.0, rsq / points - mean * mean));
  }
  s.cars = static_cast<int>(cars.size());
  s.car_points_median = median(cars);
  if (s.far_cars > 0) s.far_car_cabin_share = cabin_sum / s.far_cars;
  if (s.cars_labelled > 0) s.cars_turned_fraction = static_cast<double>(turned) / s.cars_labelled;
  const int bins = params_.histogram_bins;
  s.mean_reflectance_histogram = histogram(s.cells, kIntensityMean, bins);
  s.planar_histogram = histogram(s.cells, kPlanar, bins);
  s.linear_histogram = histogram(s.cells, kLinear, bins);
  return s;
}

double SimToRealStatistics::classifierAuc(const std::vector<CellSample>& a,
                                          const std::vector<CellSample>& b, std::uint64_t seed,
                                          int* train, int* test) const {
  if (a.empty() || b.empty())
    throw std::invalid_argument("SimToRealStatistics::classifierAuc: both cell sets needed");
  const std::size_t n = std::min(
      {a.size(), b.size(), static_cast<std::size_t>(std::max(2, params_.classifier_cells))});
  SimRandom rng(seed, 0x415543ull /* "AUC" */);
  // Seeded draw of n cells from each set (partial Fisher-Yates), then one shuffled pool.
  auto draw = [&](const std::vector<CellSample>& v) {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng.next() % (v.size() - i));
      std::swap(idx[i], idx[j]);
    }
    idx.resize(n);
    return idx;
  };
  const std::vector<std::size_t> ia = draw(a), ib = draw(b);
  struct Item {
    const CellSample* cell;
    int label;
  };
  std::vector<Item> pool;
  pool.reserve(2 * n);
  for (std::size_t i : ia) pool.push_back({&a[i], 1});
  for (std::size_t i : ib) pool.push_back({&b[i], 0});
  for (std::size_t i = pool.size(); i > 1; --i)
    std::swap(pool[i - 1], pool[static_cast<std::size_t>(rng.next() % i)]);
  const std::size_t n_train = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::lround(params_.classifier_train_fraction * pool.size())), 1,
      pool.size() - 1);
  constexpr int kBase = 7;  // mean and variance of reflectance, 3 shape factors, height, range
  auto row = [](const CellSample& c, double* x) {
    const double base[kBase] = {c.features[kIntensityMean],
                                c.features[kIntensityVariance],
                                c.features[kLinear],
                                c.features[kPlanar],
                                c.features[kScatter],
                                c.height,
                                c.range};
    for (int k = 0; k < kBase; ++k) {
      x[k] = base[k];
      x[kBase + k] = base[k] * base[k];
    }
  };
  auto matrix = [&](std::size_t lo, std::size_t hi, std::vector<int>& y) {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(hi - lo), 2 * kBase);
    y.clear();
    double x[2 * kBase];
    for (std::size_t i = lo; i < hi; ++i) {
      row(*pool[i].cell, x);
      for (int k = 0; k < 2 * kBase; ++k) X(static_cast<Eigen::Index>(i - lo), k) = x[k];
      y.push_back(pool[i].label);
    }
    return X;
  };
  std::vector<int> y_train, y_test;
  const Eigen::MatrixXd X_train = matrix(0, n_train, y_train);
  const Eigen::MatrixXd X_test = matrix(n_train, pool.size(), y_test);
  if (train) *train = static_cast<int>(y_train.size());
  if (test) *test = static_cast<int>(y_test.size());
  const auto both = [](const std::vector<int>& y) {
    const auto ones = std::count(y.begin(), y.end(), 1);
    return ones > 0 && ones < static_cast<std::ptrdiff_t>(y.size());
  };
  if (!both(y_train) || !both(y_test))
    throw std::invalid_argument("SimToRealStatistics::classifierAuc: too few cells to split");
  LogisticRegression lr;
  lr.setL2(params_.classifier_l2);
  lr.fit(X_train, y_train);
  const Eigen::VectorXd p = lr.predict(X_test);
  return areaUnderRocCurve(std::vector<double>(p.data(), p.data() + p.size()), y_test);
}

SimToRealComparison SimToRealStatistics::compare(const SimToRealSummary& sim,
                                                 const SimToRealSummary& real,
                                                 std::uint64_t seed) const {
  if (sim.full_frames == 0 || real.full_frames == 0)
    throw std::invalid_argument("SimToRealStatistics::compare: no full 360-degree scan on " +
                                std::string(sim.full_frames == 0 ? "the first" : "the second") +
                                " side");
  SimToRealComparison c;
  auto rel = [&](const std::string& q, double s, double r, double target) {
    SimToRealRow row;
    row.quantity = q;
    row.kind = "relative";
    row.simulated = s;
    row.real = r;
    // A gap relative to a second side of 0 is undefined: infinite, so it is never within target.
    row.value = r != 0 ? (s - r) / std::abs(r)
                       : (s == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), s));
    row.target = target;
    c.rows.push_back(row);
  };
  char name[128];
  rel("occupied " + std::to_string(params_.cell_size).substr(0, 3) + " m cells per frame",
      sim.cells_per_frame, real.cells_per_frame, 0.15);
  rel("points per occupied cell", sim.points_per_cell, real.points_per_cell, 0.15);
  rel("ground-return fraction", sim.ground_fraction, real.ground_fraction, 0.15);
  std::snprintf(name, sizeof name, "points beyond %.0f m (fraction)", params_.far_range);
  rel(name, sim.far_fraction, real.far_fraction, 0.30);
  std::snprintf(name, sizeof name, "reflectance < %.2f (fraction of points)",
                params_.dark_reflectance);
  rel(name, sim.dark_fraction, real.dark_fraction, 0.30);
  rel("reflectance std", sim.reflectance_std, real.reflectance_std, 0.15);
  std::snprintf(name, sizeof name, "car points, cars at %.0f-%.0f m (median)",
                params_.car_min_range, params_.car_max_range);
  rel(name, sim.car_points_median, real.car_points_median, 0.20);
  std::snprintf(name, sizeof name,
                "cars at %.0f-%.0f m: share of returns above %.0f %% of the box height (mean)",
                params_.far_car_min_range, params_.far_car_max_range,
                100.0 * params_.cabin_fraction);
  rel(name, sim.far_car_cabin_share, real.far_car_cabin_share, 0.30);
  std::snprintf(name, sizeof name, "cars turned > %.0f deg from the axes (fraction of labels)",
                params_.car_turned_degrees);
  rel(name, sim.cars_turned_fraction, real.cars_turned_fraction, 0.30);
  auto tv = [&](const std::string& q, const std::vector<double>& a, const std::vector<double>& b) {
    SimToRealRow row;
    row.quantity = q;
    row.kind = "tv";
    row.value = histogramDistance(a, b);
    row.target = 0.08;
    c.rows.push_back(row);
  };
  std::snprintf(name, sizeof name, "cells above ground within %.0f m: mean-reflectance TV",
                params_.cell_max_range);
  tv(name, sim.mean_reflectance_histogram, real.mean_reflectance_histogram);
  tv("same cells: c_planar TV", sim.planar_histogram, real.planar_histogram);
  tv("same cells: c_linear TV", sim.linear_histogram, real.linear_histogram);
  SimToRealRow auc;
  auc.quantity = "same cells: logistic-regression AUC, one set vs the other";
  auc.kind = "auc";
  auc.value = classifierAuc(sim.cells, real.cells, seed, &c.classifier_train_cells,
                            &c.classifier_test_cells);
  auc.target = 0.60;
  c.rows.push_back(auc);
  return c;
}

std::string simToRealMarkdownTable(const SimToRealComparison& c, const SimToRealSummary& sim,
                                   const SimToRealSummary& real, const std::string& sim_name,
                                   const std::string& real_name) {
  std::ostringstream out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "| statistic | %s (%d full frames, %d cars) | %s (%d full frames, %d cars) | gap "
                "| target | met |\n|---|---:|---:|---:|---:|:---:|\n",
                sim_name.c_str(), sim.full_frames, sim.cars, real_name.c_str(), real.full_frames,
                real.cars);
  out << buf;
  for (const auto& r : c.rows) {
    if (r.kind == "relative") {
      const bool big = std::abs(r.real) >= 100 || std::abs(r.simulated) >= 100;
      char gap[32];
      if (std::isinf(r.value))
        std::snprintf(gap, sizeof gap, "undefined (second is 0)");
      else
        std::snprintf(gap, sizeof gap, "%+.1f %%", 100.0 * r.value);
      std::snprintf(buf, sizeof buf,
                    big ? "| %s | %.0f | %.0f | %s | ±%.0f %% | %s |\n"
                        : "| %s | %.4f | %.4f | %s | ±%.0f %% | %s |\n",
                    r.quantity.c_str(), r.simulated, r.real, gap, 100.0 * r.target,
                    r.within() ? "yes" : "**no**");
    } else {
      std::snprintf(buf, sizeof buf, "| %s | | | %.3f | ≤ %.2f | %s |\n", r.quantity.c_str(),
                    r.value, r.target, r.within() ? "yes" : "**no**");
    }
    out << buf;
  }
  return out.str();
}

}  // namespace pcl_vote3deep
