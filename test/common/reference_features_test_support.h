// Brute-force reference for the VoxelFeatureEstimation tests: a std::map from cell coordinate
// to the cell's points and the textbook formulas (two-pass mean/variance in double, covariance,
// Eigen::SelfAdjointEigenSolver).  Deliberately shares no code with the library.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

namespace vote3deep_test {

struct RefCell {
  std::array<int, 3> coord{};
  std::size_t n = 0;
  double centroid[3] = {0, 0, 0};
  double f[6] = {0, 0, 0, 0, 0, 0};
};

struct RefOptions {
  double cell = 0.2;
  float yaw = 0.0f;
  bool crop = false;
  float crop_min[3] = {0, 0, 0};
  float crop_max[3] = {0, 0, 0};
};

/// Cells in lexicographic (i, j, k) order, as std::map orders tuples.
template <typename PointT>
std::vector<RefCell> referenceFeatures(const pcl::PointCloud<PointT>& cloud, const RefOptions& o,
                                       bool has_intensity = true) {
  struct P {
    double x, y, z, r;
  };
  std::map<std::tuple<int, int, int>, std::vector<P>> cells;
  const float c = std::cos(o.yaw), s = std::sin(o.yaw);
  const float cs = static_cast<float>(o.cell);
  for (const PointT& p : cloud.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (o.crop && (p.x < o.crop_min[0] || p.y < o.crop_min[1] || p.z < o.crop_min[2] ||
                   p.x > o.crop_max[0] || p.y > o.crop_max[1] || p.z > o.crop_max[2]))
      continue;
    // R_z(yaw) in float, as documented.
    const float x = o.yaw != 0.0f ? c * p.x - s * p.y : p.x;
    const float y = o.yaw != 0.0f ? s * p.x + c * p.y : p.y;
    const float z = p.z;
    const auto key = std::make_tuple(
        static_cast<int>(std::floor(static_cast<double>(x) / static_cast<double>(cs))),
        static_cast<int>(std::floor(static_cast<double>(y) / static_cast<double>(cs))),
        static_cast<int>(std::floor(static_cast<double>(z) / static_cast<double>(cs))));
    double r = 0.0;
    if constexpr (pcl::traits::has_intensity_v<PointT>) r = has_intensity ? p.intensity : 0.0;
    cells[key].push_back(P{x, y, z, r});
  }
  std::vector<RefCell> out;
  for (const auto& [key, pts] : cells) {
    RefCell rc;
    rc.coord = {std::get<0>(key), std::get<1>(key), std::get<2>(key)};
    rc.n = pts.size();
    const double n = static_cast<double>(pts.size());
    double m[4] = {0, 0, 0, 0};
    for (const P& p : pts) {
      m[0] += p.x;
      m[1] += p.y;
      m[2] += p.z;
      m[3] += p.r;
    }
    for (double& v : m) v /= n;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    double var = 0.0;
    for (const P& p : pts) {
      const Eigen::Vector3d d(p.x - m[0], p.y - m[1], p.z - m[2]);
      cov += d * d.transpose();
      var += (p.r - m[3]) * (p.r - m[3]);
    }
    cov /= n;
    var /= n;
    rc.centroid[0] = m[0];
    rc.centroid[1] = m[1];
    rc.centroid[2] = m[2];
    rc.f[0] = 1.0;
    rc.f[1] = m[3];
    rc.f[2] = var;
    if (pts.size() >= 3) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov, Eigen::EigenvaluesOnly);
      const double l1 = es.eigenvalues()[2], l2 = es.eigenvalues()[1],
                   l3 = std::max(0.0, es.eigenvalues()[0]);
      if (l1 > 0.0) {
        rc.f[3] = (l1 - l2) / l1;
        rc.f[4] = (l2 - l3) / l1;
        rc.f[5] = l3 / l1;
      }
    }
    out.push_back(rc);
  }
  return out;
}

}  // namespace vote3deep_test
