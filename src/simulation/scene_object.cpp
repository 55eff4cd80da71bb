// SceneObject / Scene helpers.
#include "pcl_vote3deep/simulation/scene_object.h"

#include <cmath>

#include "pcl_vote3deep/simulation/scene.h"

namespace pcl_vote3deep {

const char* kittiTypeName(ObjectClass c) {
  switch (c) {
    case ObjectClass::Car:
      return "Car";
    case ObjectClass::Van:
      return "Van";
    case ObjectClass::Truck:
      return "Truck";
    case ObjectClass::Pedestrian:
      return "Pedestrian";
    case ObjectClass::PersonSitting:
      return "Person_sitting";
    case ObjectClass::Cyclist:
      return "Cyclist";
    case ObjectClass::Misc:
      return "Misc";
    case ObjectClass::Background:
      return "";
  }
  return "";
}

std::optional<ObjectClass> objectClassFromName(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(ObjectClass::Misc); ++i) {
    const auto c = static_cast<ObjectClass>(i);
    if (name == kittiTypeName(c)) return c;
  }
  return std::nullopt;
}

Eigen::Affine3f SceneObject::pose() const {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.translate(position);
  t.rotate(Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()));
  return t;
}

TriangleMesh SceneObject::worldMesh() const {
  TriangleMesh m;
  m.append(mesh, pose());
  return m;
}

OrientedBox SceneObject::labelBox() const {
  const Eigen::AlignedBox3f b = mesh.bounds();
  OrientedBox box;
  if (b.isEmpty()) {
    box.bottom_center = position;
    box.yaw = yaw;
    return box;
  }
  const Eigen::Vector3f local_bottom(0.5f * (b.min().x() + b.max().x()),
                                     0.5f * (b.min().y() + b.max().y()), b.min().z());
  box.bottom_center = pose() * local_bottom;
  box.length = b.max().x() - b.min().x();
  box.width = b.max().y() - b.min().y();
  box.height = b.max().z() - b.min().z();
  box.yaw = yaw;
  return box;
}

const char* roadLayoutName(RoadLayout layout) {
  switch (layout) {
    case RoadLayout::Straight:
      return "straight";
    case RoadLayout::Crossing:
      return "crossing";
    case RoadLayout::ParkingRows:
      return "parking_rows";
  }
  return "unknown";
}

std::size_t Scene::numTriangles() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += o.mesh.numTriangles();
  return n;
}

Eigen::Matrix3f Scene::sensorToWorld() const {
  return (Eigen::AngleAxisf(sensor_pitch, Eigen::Vector3f::UnitY()) *
          Eigen::AngleAxisf(sensor_roll, Eigen::Vector3f::UnitX()))
      .toRotationMatrix();
}

OrientedBox Scene::toSensorFrame(const OrientedBox& b) const {
  if (sensor_roll == 0.0f && sensor_pitch == 0.0f) return b;
  const Eigen::Matrix3f Rt = sensorToWorld().transpose();
  OrientedBox out = b;
  out.bottom_center = Rt * b.bottom_center;
  const Eigen::Vector3f h = Rt * Eigen::Vector3f(std::cos(b.yaw), std::sin(b.yaw), 0.0f);
  out.yaw = std::atan2(h.y(), h.x());
  return out;
}

std::vector<int> Scene::labelledObjects() const {
  std::vector<int> ids;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].isLabelled()) ids.push_back(static_cast<int>(i));
  return ids;
}

}  // namespace pcl_vote3deep
