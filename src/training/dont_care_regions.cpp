// DontCare regions as a training rule (see dont_care_regions.h).
#include "pcl_vote3deep/training/dont_care_regions.h"

#include <algorithm>

#include "pcl_vote3deep/kitti/kitti_box.h"

namespace pcl_vote3deep {

std::vector<ImageBox> dontCareRegions(const std::vector<KittiObject>& labels) {
  std::vector<ImageBox> out;
  for (const KittiObject& o : labels)
    if (o.isDontCare()) out.push_back(imageBoxOf(o));
  return out;
}

bool inDontCareRegion(const OrientedBox& box, const KittiCalibration& calib,
                      const std::vector<ImageBox>& regions, double min_fraction) {
  if (regions.empty()) return false;
  const auto b = calib.projectBoxToImage(labelFromSensorBox(box, "DontCare", calib));
  if (!b) return false;
  const ImageBox image{(*b)[0], (*b)[1], (*b)[2], (*b)[3]};
  return std::any_of(regions.begin(), regions.end(), [&](const ImageBox& r) {
    return imageBoxOverlap(image, r, OverlapCriterion::kFirst) >= min_fraction;
  });
}

}  // namespace pcl_vote3deep
