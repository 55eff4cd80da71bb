// Detections -> KITTI result lines (see kitti_results.h).
#include "pcl_vote3deep/kitti/kitti_results.h"

#include <map>
#include <string>

#include "pcl_vote3deep/kitti/kitti_box.h"

namespace pcl_vote3deep {

namespace {
KittiObject scoredLabel(const Detection& d, const KittiCalibration& calib) {
  KittiObject o = labelFromSensorBox(d.box, d.class_name, calib);
  o.score = d.score;
  o.has_score = true;
  return o;
}
}  // namespace

std::optional<KittiObject> toKittiResult(const Detection& detection, const KittiCalibration& calib,
                                         int image_width, int image_height) {
  KittiObject o = scoredLabel(detection, calib);
  const auto b = calib.projectBoxToImage(o, image_width, image_height);
  if (!b) return std::nullopt;
  o.bbox = b->cast<float>();
  return o;
}

std::vector<KittiObject> toKittiResults(const std::vector<Detection>& detections,
                                        const KittiCalibration& calib, int image_width,
                                        int image_height, int max_per_class,
                                        std::vector<Detection>* in_image) {
  std::vector<KittiObject> out;
  out.reserve(detections.size());
  if (in_image) in_image->clear();
  std::map<std::string, int> per_class;
  for (const Detection& d : detections) {
    if (max_per_class > 0 && per_class[d.class_name] >= max_per_class) continue;
    auto o = toKittiResult(d, calib, image_width, image_height);
    if (!o) continue;
    ++per_class[d.class_name];
    out.push_back(std::move(*o));
    if (in_image) in_image->push_back(d);
  }
  return out;
}

std::vector<KittiObject> toUncalibratedKittiResults(const std::vector<Detection>& detections) {
  const KittiCalibration axes = KittiCalibration::axisSwap();
  std::vector<KittiObject> out;
  out.reserve(detections.size());
  for (const Detection& d : detections) {
    KittiObject o = scoredLabel(d, axes);
    o.bbox = Eigen::Vector4f(0, 0, 0, 0);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace pcl_vote3deep
