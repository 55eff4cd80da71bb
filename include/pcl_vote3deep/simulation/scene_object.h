// SceneObject: one thing in a simulated scene -- a labelled road user (car, van, truck,
// pedestrian, sitting person, cyclist, misc) or unlabelled background (ground, buildings,
// vegetation, poles, bins...) -- as a mesh in its own frame plus a pose on the ground.
// Its label box is the tight box of its mesh.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/simulation/triangle_mesh.h"

namespace pcl_vote3deep {

/// What an object is.  The first seven have KITTI label names; Background is never labelled.
enum class ObjectClass : std::uint8_t {
  Car = 0,
  Van,
  Truck,
  Pedestrian,
  PersonSitting,
  Cyclist,
  Misc,
  Background
};

/// KITTI's type string ("Car", "Van", "Truck", "Pedestrian", "Person_sitting", "Cyclist",
/// "Misc"); "" for Background.
const char* kittiTypeName(ObjectClass c);
/// Inverse of kittiTypeName; nullopt for an unknown name.
std::optional<ObjectClass> objectClassFromName(const std::string& name);

struct SceneObject {
  ObjectClass object_class = ObjectClass::Background;
  /// Geometry in the object frame: x forward (heading), y left, z up; z = 0 is the ground.
  TriangleMesh mesh;
  /// Pose: the object frame's origin in the velodyne frame and its heading about z.
  Eigen::Vector3f position{0, 0, 0};
  float yaw = 0.0f;
  bool moving = false;  ///< for statistics only (parked vs moving vehicles)
  /// Per-object brightness factor applied to every material albedo (paint colour, clothing).
  float albedo_scale = 1.0f;
  /// Factor on the reported reflectance (not the return probability) of the object's CarPaint:
  /// dark paints at 905 nm answer, but with an intensity near 0 (KITTI cars).  1 = as the albedo.
  float paint_reflectance_scale = 1.0f;

  bool isLabelled() const { return object_class != ObjectClass::Background; }
  /// Object -> velodyne transform.
  Eigen::Affine3f pose() const;
  /// The mesh in the velodyne frame.
  TriangleMesh worldMesh() const;
  /// The tight box of the mesh (its object-frame bounds), placed in the velodyne frame.
  OrientedBox labelBox() const;
};

}  // namespace pcl_vote3deep
