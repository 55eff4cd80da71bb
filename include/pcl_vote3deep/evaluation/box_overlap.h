// Box overlaps used by the KITTI object benchmark: axis-aligned image boxes, and rotated 3D boxes
// in the rectified camera frame, whose ground-plane (x, z) footprints are intersected with the
// project's one rectangle intersection (geometry/rotated_rectangle.h; bird's-eye view), times the
// overlap of their vertical extents (3D).
#pragma once

#include <array>

#include "pcl_vote3deep/geometry/overlap_criterion.h"
#include "pcl_vote3deep/geometry/rotated_rectangle.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// An image box in pixels (left, top, right, bottom), no +1 pixel convention.
struct ImageBox {
  double left = 0, top = 0, right = 0, bottom = 0;
  double area() const { return (right - left) * (bottom - top); }
};

/// A 3D box in KITTI's rectified camera frame (x right, y down, z forward): (x, y, z) is the
/// centre of the bottom face, the box spans y in [y - height, y], and rotation_y is the yaw
/// about the y axis (a heading of 0 points along +x, -pi/2 along +z).
struct CameraBox3D {
  double x = 0, y = 0, z = 0;
  double height = 0, width = 0, length = 0;
  double rotation_y = 0;
  double volume() const { return height * width * length; }
};

/// The image box of a label (its bbox fields).
ImageBox imageBoxOf(const KittiObject& object);
/// The 3D box of a label.
CameraBox3D cameraBoxOf(const KittiObject& object);

/// Overlap of two image boxes; 0 if they do not intersect.
double imageBoxOverlap(const ImageBox& a, const ImageBox& b,
                       OverlapCriterion criterion = OverlapCriterion::kUnion);

/// A box's ground-plane footprint as a rectangle in the camera's (x, z) plane (its corners():
/// the 4 ground-plane corners in polygon order).
RotatedRectangle groundFootprint(const CameraBox3D& box);

/// Area of the intersection of two boxes' ground-plane footprints (Boost.Geometry polygons).
double rotatedFootprintIntersectionArea(const CameraBox3D& a, const CameraBox3D& b);
/// Overlap of the vertical extents [y - height, y] of two boxes (>= 0).
double verticalOverlap(const CameraBox3D& a, const CameraBox3D& b);

/// Bird's-eye-view overlap: footprint intersection over footprint union (or over a's area).
double rotatedBoxIouBev(const CameraBox3D& a, const CameraBox3D& b,
                        OverlapCriterion criterion = OverlapCriterion::kUnion);
/// 3D overlap: footprint intersection times vertical overlap, over the union volume (or over
/// a's volume).
double rotatedBoxIou3d(const CameraBox3D& a, const CameraBox3D& b,
                       OverlapCriterion criterion = OverlapCriterion::kUnion);

}  // namespace pcl_vote3deep
