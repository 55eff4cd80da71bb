// KITTI's per-class label sizes (see kitti_label_convention.h).
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

#include <strings.h>

namespace pcl_vote3deep {

std::optional<KittiLabelConvention> kittiLabelConvention(const std::string& type) {
  // Spreads (standard deviations) of the labels in data/kitti_sample, data/kitti_extra and
  // data/kitti_extra2.
  if (strcasecmp(type.c_str(), "Car") == 0)
    return KittiLabelConvention{{3.88f, 0.41f}, {1.63f, 0.13f}, {1.53f, 0.13f}};
  if (strcasecmp(type.c_str(), "Pedestrian") == 0)
    return KittiLabelConvention{{0.84f, 0.25f}, {0.66f, 0.17f}, {1.76f, 0.12f}};
  if (strcasecmp(type.c_str(), "Cyclist") == 0)
    return KittiLabelConvention{{1.76f, 0.16f}, {0.60f, 0.12f}, {1.74f, 0.06f}};
  return std::nullopt;
}

}  // namespace pcl_vote3deep
