// OrientationBins: the detector's N orientations, written down once.
//
// Convention.  Bin k (0 <= k < N) stands for the object heading theta_k = k * span / N (rad,
// about the sensor z axis, counter-clockwise from +x).  The network for bin k runs on the cloud
// rotated by gridYaw(k) = -theta_k before discretisation (VoxelFeatureEstimation::setYaw), so an
// object with heading theta_k lies along the grid's +x axis there: every network is trained on
// objects facing +x (span 2 pi) or along the x axis either way (span pi).  A cell scoring above the
// threshold in bin k becomes the class's fixed box centred on that cell's centre (mapped back to
// the sensor frame through the grid's yaw, SparseFeatureGrid::cellCenter) with yaw theta_k.
// With span = pi (the default) headings theta and theta + pi share a bin: boxes are symmetric
// under a half turn, so 2D, bird's-eye and 3D overlaps do not change, and the detector reports
// theta_k in [0, pi); orientation similarity (AOS) then scores only the axis, not the direction.
// Heading refinement (Vote3DeepDetector::setHeadingRefinement) may move a box's yaw by up to half
// a bin width from theta_k, unwrapped: it stays on its bin's side of the half turn.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

class OrientationBins {
 public:
  /// count >= 1 bins over span (pi or 2 pi).  Throws std::invalid_argument otherwise.
  explicit OrientationBins(int count = 4, double span = kPi) : count_(count), span_(span) {
    if (count < 1 || count > 360)
      throw std::invalid_argument("OrientationBins: count " + std::to_string(count) +
                                  " outside [1, 360]");
    if (!(std::abs(span - kPi) < 1e-6 || std::abs(span - kTwoPi) < 1e-6))
      throw std::invalid_argument("OrientationBins: span must be pi or 2 pi");
  }
  int count() const { return count_; }
  double span() const { return span_; }
  /// Angular width of one bin.
  double width() const { return span_ / count_; }
  /// Heading theta_k of bin k.
  double heading(int k) const { return k * width(); }
  /// Yaw the cloud is rotated by for bin k (VoxelFeatureEstimation::setYaw): -theta_k.
  double gridYaw(int k) const { return -heading(k); }
  /// Whether bin k is also a bin of the coarser set of `coarse_count` bins over the same span:
  /// coarse_count divides count() and theta_k is one of the coarse set's headings.  A model
  /// trained for fewer orientations runs on these bins of a finer pass.
  bool isCoarseBin(int k, int coarse_count) const {
    return coarse_count >= 1 && count_ % coarse_count == 0 && k % (count_ / coarse_count) == 0;
  }
  /// The bin whose heading is nearest to `heading` (modulo span).
  int binOf(double h) const {
    const double a = wrapAnglePositive(h, span_);
    const int k = static_cast<int>(std::lround(a / width()));
    return k % count_;
  }
  /// heading - theta_binOf(heading), wrapped into [-width/2, width/2].
  double residual(double h) const {
    const double r = wrapAnglePositive(h, span_) - heading(binOf(h));
    return std::remainder(r, span_);
  }

 private:
  int count_;
  double span_;
};

}  // namespace pcl_vote3deep
