// KittiLabelConvention: how KITTI's annotators drew the 3D boxes of each class -- the mean and
// spread of the labelled length, width and height.  Cars are boxed tight to the body; people
// are boxed around arms and stride (a walking pedestrian's label is 0.84 m long on average
// while the body is about 0.3 m deep), cyclists around bicycle and rider.  The simulator draws
// its labels by it (simulation/label_annotation.h) and a trainer may report it as the class's
// box, so that detections are boxed as the benchmark's ground truth is.  It is a BoxSizePrior
// (geometry/box_size_prior.h), the box fit's prior for these classes.
#pragma once

#include <optional>
#include <string>

#include "pcl_vote3deep/geometry/box_size_prior.h"

namespace pcl_vote3deep {

/// One dimension of a class's labels (metres): mean and standard deviation.
using KittiLabelDimension = SizeDistribution;

/// A class's label sizes.  Means: the public KITTI object training set (Car 3.88 x 1.63 x 1.53,
/// Pedestrian 0.84 x 0.66 x 1.76, Cyclist 1.76 x 0.60 x 1.74 m, l x w x h); spreads: the real
/// labels of the frames in data/ (46 cars, 20 pedestrians, 7 cyclists).
using KittiLabelConvention = BoxSizePrior;

/// The convention of "Car", "Pedestrian" or "Cyclist" (case-insensitive); nullopt for other
/// types.
std::optional<KittiLabelConvention> kittiLabelConvention(const std::string& type);

}  // namespace pcl_vote3deep
