// CentreRefinement: a detection's centre, moved onto its points across the line of sight and
// onto the local ground.
//
// The paper's detector places each box at the centre of the score cell it won (0.2 m cells for
// pedestrians and cyclists), and the network's peak lies a cell or so beside a small object as
// often as on it.  A pedestrian 20 m away is ~23 pixels wide, so 0.1 m of lateral error costs a
// sixth of its image-plane overlap, and the lateral position is what limits the pedestrians' AP
// on simulated frames (docs/detection.md, "Choices and measurements").  This step, not in the
// paper and off in the library by default, moves the centre
//  - across the sensor's line of sight to the mean of the points of its footprint: a person's or
//    a rider's visible surface is about symmetric across the ray, so that mean is the object's
//    centre there, while along the ray the points lie on the near surface only and the centre is
//    kept;
//  - vertically, the box's bottom to the local ground: the median height of the points in a ring
//    around the footprint near the box's bottom (the score cell's height is quantised to 0.2 m).
// docs/detection.md ("Centre refinement", "Choices and measurements") has what it changes per
// class.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace pcl_vote3deep {

/// `centre` moved along the unit direction perpendicular to the ray from `sensor` to it, by the
/// mean offset of the finite `points` (ground-plane x, y) along that direction; unchanged with
/// fewer than `min_points` finite points or with the centre at the sensor.  Throws
/// std::invalid_argument for a non-finite centre or sensor.
Eigen::Vector2f refineCentreAcrossRay(const std::vector<Eigen::Vector2f>& points,
                                      const Eigen::Vector2f& centre, const Eigen::Vector2f& sensor,
                                      int min_points = 3);

/// Where the ground is looked for around a box (GroundRing): points whose footprint distance
/// (the larger of the two box-frame distances beyond the box's half extents) lies in
/// [inner, outer] m and whose height is within `band` m of the box's bottom.
struct GroundRing {
  float inner = 0.2f;  ///< m beyond the footprint: clear of the object's own points
  float outer = 1.7f;  ///< m beyond the footprint
  float band = 0.4f;   ///< m above and below the box's bottom
  int min_points = 5;  ///< fewer ground points: the bottom is kept
};

/// The local ground height: the median of `heights` (the ring's points), or nothing with fewer
/// than `min_points` finite heights.  Non-finite heights are skipped.
std::optional<float> groundHeight(std::vector<float> heights, int min_points = 5);

}  // namespace pcl_vote3deep
