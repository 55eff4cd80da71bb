#include "pcl_vote3deep/training/hard_negative_miner.h"

#include <algorithm>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace pcl_vote3deep {

std::vector<TrainingExample> mineHardNegatives(const Model& model, const TrainingSet& set,
                                               int frame_index, const CropExtractor& extractor,
                                               const HardNegativeOptions& options) {
  const TrainingFrame& frame = set.frames().at(static_cast<std::size_t>(frame_index));
  pcl::PointCloud<pcl::PointXYZI> raw;
  loadPointCloud(frame.cloud_path, raw);
  const auto cloud = cameraViewCloud(raw, frame.calibration);
  Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(model);
  detector.setNumOrientations(extractor.bins().count());
  detector.setOrientationSpan(extractor.bins().span());
  detector.setScoreThreshold(model.metadata.class_name, options.score_threshold);
  detector.setCalibration(frame.calibration);
  if (options.threads > 0) detector.setNumThreads(options.threads);
  detector.setInputCloud(cloud);
  std::vector<Detection> dets;
  detector.detect(dets);
  std::stable_sort(dets.begin(), dets.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<TrainingExample> out;
  for (const Detection& d : dets) {
    if (static_cast<int>(out.size()) >= options.per_frame) break;
    bool false_positive = true;
    for (const OrientedBox& o : frame.objects)
      if (bevOverlap(d.box, o) >= options.max_overlap) {
        false_positive = false;
        break;
      }
    for (const OrientedBox& o : frame.neutral)
      if (false_positive && bevOverlap(d.box, o) >= options.neutral_max_overlap)
        false_positive = false;
    if (!false_positive) continue;
    TrainingExample e = extractor.cut(
        *cloud, d.box.center(), static_cast<float>(extractor.bins().heading(d.orientation_bin)), -1,
        ExampleSource::kMinedNegative, frame_index);
    e.score = d.score;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace pcl_vote3deep
