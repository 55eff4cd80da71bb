// BoxFit: a car's box -- size, centre and heading -- fitted to the faces of it the sensor sees.
//
// The paper reports every detection as the class's one fixed box at its score cell, so a found
// car's box is off by a cell along the ray and its size is the class's whatever the car's.  This
// step (not in the paper; run for the classes whose model file asks for it) extends the heading
// refinement (detection/heading_refinement.h): after the heading is fitted to the points by the
// L-shape closeness criterion, the rectangle's four sides and the box's top are fitted to the
// points with a size prior (BoxSizePrior: the model's, ModelMetadata::refinement; KITTI's label
// convention, kitti/kitti_label_convention.h, for the bundled car model).  In the
// box frame of the fitted heading, the objective (boxFitCost) of a box is
//   sum over points  w_out * (its distance outside the box, L1 over the axes)
//                  + w_vis * (its distance to the nearest side the sensor sees)
//   + w_prior * N * sum over length, width, height ((size - mean) / sd)^2
// with each size kept within mean +- max_sds * sd, and the height measured from the bottom
// (the local ground where the caller found one).  On each axis of the box frame the sensor sees
// the side facing it when it lies beyond the points' extent on that axis (and neither side when
// it lies within it: it looks at the other axis' side head-on), and where the points near that
// extreme spread along it as a face's do (0.6 m; an occluder's cut leaves a column); the
// visibility is fixed by the points, so moving a box cannot make a side visible.  An axis with
// no seen side keeps the detection's centre as far as covering the points allows.  The visible
// sides (one or two, the L) are drawn onto their points, the points keep the box from cutting them
// off, and a side nobody sees stays where the prior puts it: the box covers the visible points with
// its unseen sides extended away from the sensor, at the prior size unless the points reach
// further.  Free space is not used: the points can lengthen a box beyond the prior, never shorten
// it below.  docs/detection.md ("Box fit") has what it changes.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/geometry/box_size_prior.h"
#include "pcl_vote3deep/geometry/oriented_box.h"

namespace pcl_vote3deep {

/// The heading band (BoxFitOptions::heading_band) of the detector's box fit, m: a car's body below
/// its windows (the SemanticKITTI instance fit uses the same, simulation/semantic_kitti_objects.h).
constexpr float kBoxFitHeadingBand = 1.0f;

/// Weights and limits of the box fit (the objective in the file comment).
struct BoxFitOptions {
  float outside_weight = 1.0f;  ///< w_out: per point and metre outside the box, > 0
  /// w_vis: per point and metre from the nearest visible side, >= 0.  Well below w_out, so a
  /// side sits at the outer edge of its points (w_vis / (w_out + w_vis) of them outside, ~5 %):
  /// a real car's end is not flat (bumper, sloping window) and its label encloses the bumper.
  float visible_weight = 0.05f;
  float prior_weight = 0.005f;  ///< w_prior: per point, times the squared size deviations, > 0
  float max_sds = 2.0f;         ///< each size within mean +- max_sds standard deviations, > 0
  int min_points = 8;           ///< fewer finite points: the prior box (fitBox)
  HeadingSearch heading;        ///< the heading search (refineHeading) before the sides are fitted
  /// The heading is searched on the points at most this far above the bottom (m; 0: all of
  /// them; all of them too where fewer than heading.min_points are): a car's roof and window
  /// returns fill its footprint and blur the L of its sides.
  float heading_band = 0.0f;
  /// Also fit the sides at the searched heading turned a quarter turn (length and width
  /// swapped) and keep the fit of lower cost: the closeness criterion finds the L's orientation
  /// only modulo a quarter turn, so which of its axes is the length is the prior's choice, not
  /// the orientation bin's.
  bool quarter_turn = false;
};

/// The objective of `box` for the finite `points` (sensor frame) seen from `sensor` (ground-plane
/// x, y), as in the file comment; +infinity for a size outside the prior's limits.  Points below
/// the box's bottom count only in the ground plane.  Throws std::invalid_argument for invalid
/// options or a prior with a non-positive mean or spread.
double boxFitCost(const std::vector<Eigen::Vector3f>& points, const OrientedBox& box,
                  const Eigen::Vector2f& sensor, const BoxSizePrior& prior,
                  const BoxFitOptions& options = BoxFitOptions());

/// The box fitted to `points` (sensor frame; those of the detection's footprint above its
/// bottom) from the detection's `box`: heading by refineHeading within options.heading around
/// box.yaw (not wrapped; on the points of options.heading_band), then the sides and the top
/// minimising boxFitCost at that heading (coordinate descent from the points' extents, each side
/// and the top on a coarse-to-fine 1D search) -- and with options.quarter_turn at that heading
/// turned a quarter turn towards box.yaw's side too, the lower cost kept -- the bottom at
/// `ground` where given, else the box's.  With fewer than
/// options.min_points finite points (or a non-finite sensor) the prior box: the prior's mean
/// size, at the box's centre, heading and bottom (on `ground` where given).  Never throws for
/// degenerate points (collinear, coincident, none); throws std::invalid_argument like
/// boxFitCost and for a non-finite box.
OrientedBox fitBox(const std::vector<Eigen::Vector3f>& points, const OrientedBox& box,
                   const Eigen::Vector2f& sensor, std::optional<float> ground,
                   const BoxSizePrior& prior, const BoxFitOptions& options = BoxFitOptions());

}  // namespace pcl_vote3deep
