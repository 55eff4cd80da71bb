// ObjectFactory: meshes with shape for every road user and clutter item -- cars with hood,
// cabin, trunk, wheels and glass windows; vans and trucks; articulated pedestrians in walking,
// standing and arm poses; cyclists (rider on a bicycle); sitting persons; trees, bushes, poles,
// signs, bollards, trash bins, fences, buildings.  Sizes are drawn from KITTI's ranges.
// Every mesh is in the object frame (x forward, y left, z up, z = 0 on the ground).
#pragma once

#include "pcl_vote3deep/simulation/scene_object.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

/// Shape parameters of a vehicle (metres).  Car: l 3.2-5.5, w 1.4-2.0, h 1.3-1.9 (KITTI).
struct VehicleShape {
  ObjectClass object_class = ObjectClass::Car;  ///< Car, Van or Truck
  float length = 4.2f, width = 1.75f, height = 1.5f;
  float hood_fraction = 0.27f;   ///< share of the length in front of the windscreen
  float trunk_fraction = 0.20f;  ///< share of the length behind the rear window
  float wheel_radius = 0.32f;
  float albedo_scale = 1.0f;  ///< paint brightness factor (dark to white cars)
  /// Factor on the paint's reported reflectance only (dark paint: ~0; it still returns).
  float paint_reflectance_scale = 1.0f;
};

/// Pose of a person.
enum class PedestrianPose : std::uint8_t { Standing = 0, Walking, ArmsRaised, Sitting };

/// Shape parameters of a person (metres).
struct PersonShape {
  float height = 1.75f;  ///< standing height, KITTI pedestrians 1.4-2.0
  float shoulder_width = 0.45f;
  float depth = 0.28f;  ///< front-to-back thickness of the torso
  PedestrianPose pose = PedestrianPose::Standing;
  float gait_phase = 0.0f;  ///< walking phase, radians
  float clothing_albedo_scale = 1.0f;
};

class ObjectFactory {
 public:
  /// Random shapes in KITTI's size ranges.
  static VehicleShape randomVehicleShape(ObjectClass object_class, SimRandom& rng);
  static PersonShape randomPersonShape(SimRandom& rng, bool sitting = false);

  static SceneObject makeVehicle(const VehicleShape& shape);
  static SceneObject makePerson(const PersonShape& shape);  ///< Pedestrian or PersonSitting
  /// Rider on a bicycle; the bicycle is 1.6-1.9 m long.
  static SceneObject makeCyclist(const PersonShape& rider, float bike_length);
  /// Misc: e.g. a trailer or a wheelie container (labelled "Misc").
  static SceneObject makeMisc(SimRandom& rng);
  /// A random object of the class (random shape and pose).
  static SceneObject makeRandom(ObjectClass object_class, SimRandom& rng);

  // Background clutter (ObjectClass::Background).
  static SceneObject makeTree(SimRandom& rng);
  static SceneObject makeBush(SimRandom& rng);
  static SceneObject makePole(SimRandom& rng);  ///< street light / utility pole
  /// Traffic sign post: one plate, or (40 %) two or three stacked.
  static SceneObject makeSign(SimRandom& rng);
  /// Traffic-light post: signal head at the top, often a pedestrian signal lower down, a
  /// push-button box at hand height and a sign plate -- pedestrian-sized vertical clutter (the
  /// bundled pedestrian model's false alarms on real frames sat on such posts).
  static SceneObject makeTrafficLight(SimRandom& rng);
  /// Street cabinet (traffic-signal controller, utility box): 0.4-0.9 m wide, 0.9-1.6 m tall.
  static SceneObject makeCabinet(SimRandom& rng);
  /// Red-and-white delineator / warning board on a foot, 0.9-1.3 m tall.
  static SceneObject makeDelineator(SimRandom& rng);
  static SceneObject makeBollard(SimRandom& rng);
  static SceneObject makeTrashBin(SimRandom& rng);
  /// A hedge of the given length along the object's x axis (overlapping noisy blobs).
  static SceneObject makeHedge(float length, SimRandom& rng);
  /// A fence segment of the given length along the object's x axis.
  static SceneObject makeFence(float length, SimRandom& rng);
  /// A building block: footprint length x depth (x along the street), height, facade detail.
  static SceneObject makeBuilding(float length, float depth, float height, SimRandom& rng);
};

}  // namespace pcl_vote3deep
