// Material table.  Albedo values are typical 905 nm reflectivities (asphalt 0.1-0.2, concrete
// 0.3-0.4, foliage 0.3-0.5, car paint 0.2-0.6 depending on colour; Velodyne's HDL-64E manual
// quotes 10% pavement and 80% cars/foliage as its range specification targets), then scaled so
// that the simulated reflectance histogram matches data/kitti_sample (see hdl64e_sensor.h).
// Glass: windows are transparent and specular at 905 nm; what returns is a weak diffuse echo
// (film, dirt, the tint layer), so most pulses return at a few metres and almost none beyond
// ~30 m: return probability 0.6 at an effective albedo of 0.02 (50 % detection range 17 m), the
// value that gives far cars' cabins the real frames' share of returns (docs/results.md,
// "Measurements behind constants").
#include "pcl_vote3deep/simulation/material.h"

#include <array>

namespace pcl_vote3deep {

namespace {
const std::array<Material, static_cast<std::size_t>(MaterialId::Count)> kMaterials = {{
    {"asphalt", 0.36f, 0.09f, 0.98f, false},   {"road_marking", 0.55f, 0.08f, 1.0f, false},
    {"sidewalk", 0.42f, 0.09f, 1.0f, false},   {"curb", 0.40f, 0.05f, 1.0f, false},
    {"grass", 0.30f, 0.14f, 0.95f, false},     {"building", 0.44f, 0.08f, 1.0f, false},
    {"wall", 0.42f, 0.08f, 1.0f, false},       {"fence", 0.38f, 0.10f, 0.9f, false},
    {"foliage", 0.40f, 0.10f, 0.6f, false},    {"bark", 0.30f, 0.05f, 1.0f, false},
    {"pole_metal", 0.40f, 0.10f, 1.0f, false}, {"sign_face", 0.95f, 0.03f, 1.0f, true},
    {"car_paint", 0.33f, 0.10f, 0.97f, false}, {"glass", 0.02f, 0.01f, 0.60f, false},
    {"tire", 0.06f, 0.02f, 0.9f, false},       {"plate", 0.95f, 0.03f, 1.0f, true},
    {"light", 0.90f, 0.05f, 1.0f, true},       {"skin", 0.30f, 0.06f, 1.0f, false},
    {"clothing", 0.28f, 0.12f, 1.0f, false},   {"bike_frame", 0.30f, 0.10f, 1.0f, false},
    {"absorber", 0.0f, 0.0f, 0.0f, false},     {"window", 0.25f, 0.12f, 0.5f, false},
}};
}  // namespace

const Material& materialProperties(MaterialId id) {
  const auto i = static_cast<std::size_t>(id);
  return kMaterials[i < kMaterials.size() ? i : 0];
}

}  // namespace pcl_vote3deep
