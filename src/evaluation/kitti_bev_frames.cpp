// KITTI frames as sensor-frame bird's-eye-view frames (see kitti_bev_frames.h).
#include "pcl_vote3deep/evaluation/kitti_bev_frames.h"

#include <stdexcept>

#include "pcl_vote3deep/kitti/kitti_box.h"

namespace pcl_vote3deep {

std::vector<BevFrame> kittiBevFrames(const std::vector<FrameLabels>& ground_truth,
                                     const std::vector<FrameLabels>& results,
                                     const std::vector<KittiCalibration>& calibrations,
                                     KittiDifficulty counted) {
  if (results.size() != ground_truth.size() || calibrations.size() != ground_truth.size())
    throw std::invalid_argument(
        "kittiBevFrames: ground truth, results and calibrations must hold one entry per frame");
  std::vector<BevFrame> out(ground_truth.size());
  for (std::size_t i = 0; i < ground_truth.size(); ++i) {
    if (results[i].id != ground_truth[i].id)
      throw std::invalid_argument("kittiBevFrames: results frame '" + results[i].id +
                                  "' stands where ground-truth frame '" + ground_truth[i].id +
                                  "' is");
    for (const KittiObject& o : ground_truth[i].objects) {
      if (o.isDontCare()) continue;
      out[i].truths.push_back(
          {o.type, sensorBoxFromLabel(o, calibrations[i]),
           kittiWithinDifficulty(o.bboxHeight(), o.occlusion, o.truncation, counted)});
    }
    for (const KittiObject& o : results[i].objects)
      if (!o.isDontCare())
        out[i].detections.push_back({o.type, o.score, sensorBoxFromLabel(o, calibrations[i])});
  }
  return out;
}

}  // namespace pcl_vote3deep
