// Box overlaps of the KITTI object benchmark (see box_overlap.h).
#include "pcl_vote3deep/evaluation/box_overlap.h"

#include <algorithm>
#include <cmath>

#include "decimal_value.h"

namespace pcl_vote3deep {

ImageBox imageBoxOf(const KittiObject& o) {
  using detail::decimalValue;
  return ImageBox{decimalValue(o.bbox[0]), decimalValue(o.bbox[1]), decimalValue(o.bbox[2]),
                  decimalValue(o.bbox[3])};
}

CameraBox3D cameraBoxOf(const KittiObject& o) {
  using detail::decimalValue;
  CameraBox3D b;
  b.x = decimalValue(o.location.x());
  b.y = decimalValue(o.location.y());
  b.z = decimalValue(o.location.z());
  b.height = decimalValue(o.height);
  b.width = decimalValue(o.width);
  b.length = decimalValue(o.length);
  b.rotation_y = decimalValue(o.rotation_y);
  return b;
}

double imageBoxOverlap(const ImageBox& a, const ImageBox& b, OverlapCriterion criterion) {
  const double w = intervalOverlap(a.left, a.right, b.left, b.right);
  const double h = intervalOverlap(a.top, a.bottom, b.top, b.bottom);
  return overlapRatio(w * h, a.area(), b.area(), criterion);
}

RotatedRectangle groundFootprint(const CameraBox3D& box) {
  // Yaw about the camera y axis (pointing down): an object-frame point (u forward, v to the
  // side) lands at x = cos*u + sin*v, z = -sin*u + cos*v, i.e. a rectangle in the (x, z) plane
  // turned by -rotation_y.
  return RotatedRectangle{box.x, box.z, box.length, box.width, -box.rotation_y};
}

double rotatedFootprintIntersectionArea(const CameraBox3D& a, const CameraBox3D& b) {
  return intersectionArea(groundFootprint(a), groundFootprint(b));
}

double verticalOverlap(const CameraBox3D& a, const CameraBox3D& b) {
  return intervalOverlap(a.y - a.height, a.y, b.y - b.height, b.y);
}

double rotatedBoxIouBev(const CameraBox3D& a, const CameraBox3D& b, OverlapCriterion criterion) {
  return overlapRatio(rotatedFootprintIntersectionArea(a, b), a.length * a.width,
                      b.length * b.width, criterion);
}

double rotatedBoxIou3d(const CameraBox3D& a, const CameraBox3D& b, OverlapCriterion criterion) {
  const double dy = verticalOverlap(a, b);
  if (dy <= 0) return 0.0;
  return overlapRatio(rotatedFootprintIntersectionArea(a, b) * dy, a.volume(), b.volume(),
                      criterion);
}

}  // namespace pcl_vote3deep
