// Shared by the SemanticKITTI tests: synthetic labelled scans ray-cast from the sensor against
// turned boxes over flat ground (each point labelled with the class and instance of the box it
// hit, road where it hit the ground), as SemanticKITTI labels a real scan.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"
#include "pcl_vote3deep/kitti/semantic_kitti_labels.h"

namespace pcl_vote3deep {
namespace test {

constexpr float kGround = -1.73f;

struct Solid {
  OrientedBox box;
  std::uint16_t semantic, instance;
};

// Distance along the unit ray d from the origin to the box (slabs in the box frame), +inf if
// it misses.
inline float hit(const Eigen::Vector3f& d, const OrientedBox& b) {
  const float c = std::cos(b.yaw), s = std::sin(b.yaw);
  const Eigen::Vector3f o = -b.center();
  const Eigen::Vector3f ol(c * o.x() + s * o.y(), -s * o.x() + c * o.y(), o.z());
  const Eigen::Vector3f dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  const Eigen::Vector3f half(0.5f * b.length, 0.5f * b.width, 0.5f * b.height);
  float t0 = 0.0f, t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dl[a]) < 1e-9f) {
      if (std::abs(ol[a]) > half[a]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float ta = (-half[a] - ol[a]) / dl[a], tb = (half[a] - ol[a]) / dl[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
}

// An HDL-64E-like sweep (0.2 deg x 64 rings over -24.8 .. +2 deg) of the solids over flat
// ground labelled road (40); `count` (optional) counts the rays whose first hit is solid k.
inline void cast(const std::vector<Solid>& solids, pcl::PointCloud<pcl::PointXYZI>& cloud,
                 std::vector<SemanticKittiPointLabel>& labels, std::vector<int>* count = nullptr) {
  cloud.clear(), labels.clear();
  if (count) count->assign(solids.size(), 0);
  for (int ring = 0; ring < 64; ++ring) {
    const float e = (-24.8f + 26.8f * ring / 63.0f) * kPiF / 180.0f;
    for (int k = 0; k < 1800; ++k) {
      const float a = (-180.0f + 0.2f * k) * kPiF / 180.0f;
      const Eigen::Vector3f d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      float best = d.z() < 0 ? kGround / d.z() : std::numeric_limits<float>::infinity();
      int which = -1;
      for (std::size_t i = 0; i < solids.size(); ++i) {
        const float t = hit(d, solids[i].box);
        if (t < best) best = t, which = static_cast<int>(i);
      }
      if (!(best < 80.0f)) continue;
      pcl::PointXYZI p;
      p.getVector3fMap() = best * d;
      p.intensity = 0.3f;
      cloud.push_back(p);
      SemanticKittiPointLabel l;
      l.semantic = which < 0 ? 40 : solids[which].semantic;
      l.instance = which < 0 ? 0 : solids[which].instance;
      labels.push_back(l);
      if (count && which >= 0) ++(*count)[which];
    }
  }
}

inline OrientedBox carBox(float x, float y, float yaw) {
  const auto k = kittiLabelConvention("Car");
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(x, y, kGround);
  b.length = k->length.mean, b.width = k->width.mean, b.height = k->height.mean;
  b.yaw = yaw;
  return b;
}

}  // namespace test
}  // namespace pcl_vote3deep
