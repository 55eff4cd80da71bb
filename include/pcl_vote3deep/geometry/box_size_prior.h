// BoxSizePrior: what a class's boxes measure, as a distribution -- the mean and spread of their
// length, width and height.  KITTI's label convention is one (kitti/kitti_label_convention.h); a
// model file carries the one its box fit uses (engine/model_file.h, detection/box_fit.h).
#pragma once

#include <cmath>

namespace pcl_vote3deep {

/// One dimension of a box size distribution (metres): mean and standard deviation.
struct SizeDistribution {
  float mean = 0.0f;
  float sd = 0.0f;
};

/// A class's box sizes: length (along the heading), width and height.
struct BoxSizePrior {
  SizeDistribution length, width, height;

  /// The name ("length", "width", "height") of the first dimension whose mean or spread is not
  /// finite and > 0, or nullptr when every one is (the box fit needs all six positive).
  const char* invalidDimension() const {
    const SizeDistribution* d[3] = {&length, &width, &height};
    const char* names[3] = {"length", "width", "height"};
    for (int i = 0; i < 3; ++i)
      if (!(d[i]->mean > 0.0f) || !(d[i]->sd > 0.0f) || !std::isfinite(d[i]->mean) ||
          !std::isfinite(d[i]->sd))
        return names[i];
    return nullptr;
  }
};

}  // namespace pcl_vote3deep
