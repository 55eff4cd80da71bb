// HeadingRefinement: a detection's heading, refined from its points within its bin.
//
// The paper's detector reports each box at the heading of the orientation bin it scored in
// (theta_k, OrientationBins): with N bins over a half turn, up to half a bin width (22.5 deg at
// N = 4) off the object.  Cars turned off the sensor's axes (a third of the real sample's) then
// miss the image-plane overlap of 0.7 although they are found.  This step, not in the paper and
// off by default, fits the heading to the points of the box's footprint: the rectangle
// orientation that best explains them as the visible L of a box (the closeness criterion of
// Zhang et al., "Efficient L-Shape Fitting for Vehicle Detection Using Laser Scanners", IV 2017),
// searched over theta_k +- half a bin width.
//
// Thin objects (cyclists) show no L: the closeness criterion finds none in one line of points.
// For them principalAxisHeading takes the heading along the principal axis of the points (the
// direction of least squared spread across it), anywhere in the half turn, where the points are
// elongated enough to say so; a compact set (a bicycle seen end-on) keeps the bin heading.
// docs/detection.md ("Heading refinement", "Principal-axis heading", "Choices and measurements")
// has what each changes per class.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace pcl_vote3deep {

struct HeadingSearch {
  double half_width = 0.0;     ///< search heading +- half_width (rad), >= 0
  double step = 0.0174533;     ///< search step (rad), > 0 (default 1 deg)
  double min_distance = 0.01;  ///< closeness floor d0 (m), > 0: bounds one point's weight
  int min_points = 8;          ///< fewer points: the heading is returned unchanged
};

/// The heading in [heading - half_width, heading + half_width] (on the search grid, and the
/// input heading itself) whose rectangle fits `points` (ground-plane x, y) best by the closeness
/// criterion: each point counts 1 / max(d, d0), d its distance to the nearer of the rectangle's
/// two nearest edges.  Ties keep the heading nearest the input.  Non-finite points are skipped.
/// Throws std::invalid_argument for a negative half width, a non-positive step or d0, or more
/// than 100000 search steps.
double refineHeading(const std::vector<Eigen::Vector2f>& points, double heading,
                     const HeadingSearch& search);

/// The closeness score of one heading (the criterion refineHeading maximises).
double headingCloseness(const std::vector<Eigen::Vector2f>& points, double heading,
                        double min_distance);

/// The principal-axis heading's settings.
struct PrincipalAxisSearch {
  /// Least elongation (sqrt of the larger over the smaller eigenvalue of the points' covariance:
  /// their spread along the principal axis over that across it) for the axis to replace the
  /// heading, >= 1.
  double min_elongation = 2.5;
  /// Least spread (m, standard deviation) of the points along the axis, >= 0: 0.2 m is a line of
  /// 0.7 m, 40 % of a bicycle; a shorter one (a partly hidden or end-on bicycle) says nothing.
  double min_spread = 0.2;
  int min_points = 8;  ///< fewer finite points: the heading is returned unchanged
};

/// The principal axis of the finite `points` (ground-plane x, y): its direction (rad, in
/// [-pi / 2, pi / 2]), their spread along it sqrt(lambda_max) (m) and the elongation
/// sqrt(lambda_max / lambda_min) of their covariance (population; +infinity for collinear
/// points; direction 0, spread 0 and elongation 1 for coincident points or fewer than two).
struct PrincipalAxis {
  double direction = 0.0;
  double spread = 0.0;
  double elongation = 1.0;
};
PrincipalAxis principalAxis(const std::vector<Eigen::Vector2f>& points);

/// The direction of principalAxis(points) turned by a multiple of pi to lie within pi / 2 of
/// `heading` (the reported direction does not flip) where the points are at least
/// search.min_elongation elongated, spread at least search.min_spread along it and number at
/// least search.min_points; `heading` otherwise.  Throws std::invalid_argument for a
/// min_elongation below 1 or a negative min_spread (or either not finite).
double principalAxisHeading(const std::vector<Eigen::Vector2f>& points, double heading,
                            const PrincipalAxisSearch& search);

}  // namespace pcl_vote3deep
