// Material: how a surface answers a laser pulse -- diffuse albedo at 905 nm, its spread, the
// probability that a pulse returns at all (glass: low) and whether it is retro-reflective
// (licence plates, tail lights, sign faces: bright in KITTI's reflectance channel).
#pragma once

#include <cstdint>

namespace pcl_vote3deep {

/// Every surface kind the scene generator uses.  Stored per triangle.
enum class MaterialId : std::uint8_t {
  Asphalt = 0,  ///< road surface: dark (KITTI road reflectance ~0.1-0.3)
  RoadMarking,  ///< painted lane lines: brighter than asphalt
  Sidewalk,     ///< concrete / paving
  Curb,         ///< curb stone
  Grass,        ///< verge
  Building,     ///< facades (plaster, brick)
  Wall,         ///< concrete walls
  Fence,        ///< metal / wooden fences
  Foliage,      ///< leaves of trees and bushes
  Bark,         ///< tree trunks
  PoleMetal,    ///< poles, bollards, bins
  SignFace,     ///< retro-reflective sign sheeting
  CarPaint,     ///< vehicle body
  Glass,        ///< windows: few returns
  Tire,         ///< black rubber
  Plate,        ///< licence plates: retro-reflective
  Light,        ///< head / tail lights: retro-reflective
  Skin,         ///< faces, hands
  Clothing,     ///< clothes (dark to light)
  BikeFrame,    ///< bicycle frame
  Absorber,     ///< never returns (the recording car's own body, which blocks low lasers)
  Window,       ///< building windows: about half the pulses return (frames, blinds, interior)
  Count
};

struct Material {
  const char* name;
  float albedo;              ///< mean diffuse reflectivity at 905 nm, 0..1
  float albedo_spread;       ///< standard deviation of the albedo from point to point
  float return_probability;  ///< chance a pulse returns at normal incidence (glass ~0.1)
  bool retroreflective;      ///< returns strongly even at oblique incidence
};

/// The table of materials (documented with their sources in material.cpp).
const Material& materialProperties(MaterialId id);

}  // namespace pcl_vote3deep
