// SceneGenerator: builds a random street scene around the recording car -- road layout
// (straight road, crossing, parking rows) with sidewalks and curbs, buildings, walls and fences,
// vegetation, poles, signs, bollards and trash bins, parked and moving vehicles, pedestrians,
// cyclists and sitting persons -- deterministically from (scene seed, frame index).
#pragma once

#include <cstdint>

#include "pcl_vote3deep/simulation/scene.h"
#include "pcl_vote3deep/simulation/simulation_config.h"

namespace pcl_vote3deep {

class SceneGenerator {
 public:
  explicit SceneGenerator(const SceneParameters& params = SceneParameters(),
                          float mount_height = 1.73f);

  const SceneParameters& parameters() const { return params_; }

  /// The scene of frame `frame` of the data set with seed `seed`.  Same inputs, same scene.
  Scene generate(std::uint64_t seed, int frame) const;

  /// True if the ground-plane footprint of `box` (velodyne frame) is free in the scene: no
  /// overlap (with margin) with any labelled object or solid background item.  Used to place
  /// objects (also by hybrid frames).
  static bool footprintFree(const Scene& scene, const OrientedBox& box, float margin);

 private:
  SceneParameters params_;
  float mount_height_;
};

}  // namespace pcl_vote3deep
