// Scene: everything one simulated frame contains, in the velodyne frame of the recording car
// (sensor at the origin, ground plane at z = -mount height).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/simulation/scene_object.h"

namespace pcl_vote3deep {

/// The street layout a scene was built from.
enum class RoadLayout : std::uint8_t { Straight = 0, Crossing, ParkingRows };
const char* roadLayoutName(RoadLayout layout);

struct Scene {
  std::vector<SceneObject> objects;  ///< background and labelled objects, in any order
  float ground_z = -1.73f;           ///< ground height below the sensor (world frame)
  /// Tilt of the sensor against the level world (radians): the recording car's pitch and roll
  /// on its suspension and on sloped roads.  The scene is built level in a "world" frame whose
  /// origin is the sensor; rays are cast in it and the returns and labels are expressed in the
  /// sensor's own (velodyne) frame.  Zero: the velodyne frame is the world frame.
  float sensor_roll = 0.0f, sensor_pitch = 0.0f;
  RoadLayout layout = RoadLayout::Straight;
  std::uint64_t seed = 0;  ///< scene seed it was generated from
  int frame = 0;           ///< frame index it was generated from

  std::size_t numTriangles() const;
  /// Rotation taking velodyne-frame directions to the world frame (identity without tilt).
  Eigen::Matrix3f sensorToWorld() const;
  /// A world-frame box in the velodyne frame (bottom centre rotated, heading re-projected).
  OrientedBox toSensorFrame(const OrientedBox& world_box) const;
  /// Indices of the labelled objects.
  std::vector<int> labelledObjects() const;
};

}  // namespace pcl_vote3deep
