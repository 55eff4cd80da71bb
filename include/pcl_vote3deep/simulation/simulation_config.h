// SimulationConfig: every knob of the simulator -- object counts, class mix, clutter density,
// road layouts, sensor and labelling parameters -- with documented defaults, read from / written
// to a JSON file (the --config file of vote3deep_simulate).  Unknown keys and wrong types are
// errors naming the file and the key.
#pragma once

#include <string>

#include "pcl_vote3deep/simulation/hdl64e_sensor.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"

namespace pcl_vote3deep {

/// Relative weights of the labelled classes (normalised internally; all >= 0, sum > 0).
/// Defaults follow KITTI's training-set mix roughly, with more vulnerable road users so that
/// pedestrians and cyclists get enough examples.
struct ClassMix {
  float car = 0.55f;
  float van = 0.06f;
  float truck = 0.02f;
  float pedestrian = 0.20f;
  float person_sitting = 0.03f;
  float cyclist = 0.11f;
  float misc = 0.03f;
};

/// Relative weights of the road layouts.
struct LayoutMix {
  float straight = 0.5f;
  float crossing = 0.25f;
  float parking_rows = 0.25f;
};

struct SceneParameters {
  /// Labelled objects per frame, drawn uniformly in [min_objects, max_objects].  KITTI's
  /// training frames hold ~7 labelled objects (~4 cars) on average in the camera view; the
  /// simulator places objects all around (360 deg), about half of them in front.
  int min_objects = 14;
  int max_objects = 30;
  /// Share of each parking lane (streets have one on either side with probability 0.6) filled
  /// with parked cars and vans, in addition to the objects above -- KITTI's streets are lined
  /// with parked cars, which also gives the real frames' share of non-ground returns.
  float parking_lane_occupancy = 0.85f;
  /// Share of the vehicles that are parked (in rows at the road side) vs moving in lanes.
  float parked_fraction = 0.6f;
  /// Clutter items (poles, signs, bollards, bins, bushes) per 10 m of sidewalk per side.
  float clutter_density = 3.0f;
  /// Trees per 10 m of sidewalk per side.
  float tree_density = 2.0f;
  /// Probability that a block of street side is lined with buildings (else fence / open).
  float building_probability = 0.45f;
  /// Share of the street-side blocks that are not buildings which are open ground (lawns,
  /// fields) with scattered trees, bushes and scrub; the rest are fences with a wall behind or
  /// yards with a house.
  float open_fraction = 0.4f;
  /// Trees and bushes per 10 m of an open block.
  float open_vegetation_density = 6.0f;
  /// Backdrop items (trees, hedges, houses) per 10 m of street per side, on the terrain beyond
  /// the street-side blocks out to ~115 m.
  float backdrop_density = 6.0f;
  /// Terrain behind the street-side blocks: slope per side N(0.02, sigma) and undulations of up
  /// to this amplitude (m).  KITTI's streets run through hilly towns and countryside.
  float terrain_slope_sigma = 0.05f;
  float terrain_undulation = 1.5f;
  /// Per-scene sensor pitch and roll (deg, normal sigma, clipped at 2 sigma) against the level
  /// street, and variation of the sensor height above the road (m): the car on its suspension,
  /// cambered and sloped roads.  A detector trained on a ground always exactly 1.73 m below
  /// the sensor would not see real ground planes.
  float sensor_tilt_sigma_deg = 0.5f;
  float mount_height_sigma = 0.03f;
  /// Range (m) of the generated street from the sensor in x (forward/backward).
  float extent = 100.0f;
  ClassMix class_mix;
  LayoutMix layout_mix;
};

struct SimulationConfig {
  SensorParameters sensor;
  SceneParameters scene;
  LabelingParameters labeling;
  /// Fraction of frames in ImageSets/train.txt (rest in val.txt); 0.8 as the paper's split
  /// ratio of the KITTI training set is roughly half/half -- we default to 80/20.
  float train_fraction = 0.8f;

  /// Throws std::invalid_argument naming the field for out-of-range values.
  void validate() const;
};

/// Reads a JSON config (any subset of the keys; missing keys keep defaults).  Throws IoError
/// naming the file (and the offending key) on unreadable / invalid JSON, unknown keys, wrong
/// types or invalid values.
SimulationConfig loadSimulationConfig(const std::string& path);
/// Parses JSON text; `source` names it in error messages.
SimulationConfig parseSimulationConfig(const std::string& json_text,
                                       const std::string& source = "<config>");
/// The config as pretty JSON (every key, i.e. the documented defaults for a default config).
std::string simulationConfigToJson(const SimulationConfig& config);

}  // namespace pcl_vote3deep
