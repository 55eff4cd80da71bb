// The sensor-frame box (see oriented_box.h).
#include "pcl_vote3deep/geometry/oriented_box.h"

#include <cmath>

namespace pcl_vote3deep {

OrientedBox OrientedBox::fromCenter(const Eigen::Vector3f& center, float length, float width,
                                    float height, float yaw) {
  OrientedBox b;
  b.bottom_center = center - Eigen::Vector3f(0, 0, 0.5f * height);
  b.length = length;
  b.width = width;
  b.height = height;
  b.yaw = yaw;
  return b;
}

bool OrientedBox::contains(const Eigen::Vector3f& p, float margin) const {
  const Eigen::Vector3f d = p - bottom_center;
  const float c = std::cos(yaw), s = std::sin(yaw);
  const float lx = c * d.x() + s * d.y();
  const float ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= 0.5f * length + margin && std::abs(ly) <= 0.5f * width + margin &&
         d.z() >= -margin && d.z() <= height + margin;
}

Eigen::Matrix<float, 3, 8> OrientedBox::corners() const {
  const auto f = footprint().corners();
  Eigen::Matrix<float, 3, 8> out;
  for (int i = 0; i < 4; ++i) {
    out.col(i) << static_cast<float>(f[i].x()), static_cast<float>(f[i].y()), bottom_center.z();
    out.col(i + 4) << static_cast<float>(f[i].x()), static_cast<float>(f[i].y()),
        bottom_center.z() + height;
  }
  return out;
}

RotatedRectangle OrientedBox::footprint() const {
  return RotatedRectangle{bottom_center.x(), bottom_center.y(), length, width, yaw};
}

double bevOverlap(const OrientedBox& a, const OrientedBox& b, OverlapCriterion criterion) {
  const RotatedRectangle fa = a.footprint(), fb = b.footprint();
  return overlapRatio(intersectionArea(fa, fb), fa.area(), fb.area(), criterion);
}

double overlap3d(const OrientedBox& a, const OrientedBox& b, OverlapCriterion criterion) {
  const double dz = intervalOverlap(a.bottom_center.z(), a.bottom_center.z() + a.height,
                                    b.bottom_center.z(), b.bottom_center.z() + b.height);
  if (dz <= 0) return 0.0;
  const double inter = intersectionArea(a.footprint(), b.footprint()) * dz;
  return overlapRatio(inter, a.volume(), b.volume(), criterion);
}

}  // namespace pcl_vote3deep
