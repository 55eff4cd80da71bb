// Scene: everything one simulated frame contains, in the velodyne frame of the recording car
// (sensor at the origin, ground plane at z = -mount height).
#pragma once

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
  float ground_z = -1.73f;           ///< ground height in the velodyne frame
  RoadLayout layout = RoadLayout::Straight;
  std::uint64_t seed = 0;  ///< scene seed it was generated from
  int frame = 0;           ///< frame index it was generated from

  std::size_t numTriangles() const;
  /// Indices of the labelled objects.
  std::vector<int> labelledObjects() const;
};

}  // namespace pcl_vote3deep
