#include "pcl_vote3deep/training/hard_negative_miner.h"

#include <algorithm>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/kitti_results.h"
#include "pcl_vote3deep/training/dont_care_regions.h"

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
  if (options.threads > 0) detector.setNumThreads(options.threads);
  detector.setInputCloud(cloud);  // already the camera's view
  std::vector<Detection> dets;
  detector.detect(dets);
  // Only false positives the benchmark would see: boxes that project into the image.
  dets.erase(std::remove_if(dets.begin(), dets.end(),
                            [&](const Detection& d) {
                              return !toKittiResult(d, frame.calibration).has_value();
                            }),
             dets.end());
  std::stable_sort(dets.begin(), dets.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<TrainingExample> out;
  for (const Detection& d : dets) {
    if (static_cast<int>(out.size()) >= options.per_frame) break;
    const auto reaches = [&d](double limit) {
      return [&d, limit](const OrientedBox& o) { return bevOverlap(d.box, o) >= limit; };
    };
    if (std::any_of(frame.objects.begin(), frame.objects.end(), reaches(options.max_overlap)) ||
        std::any_of(frame.neutral.begin(), frame.neutral.end(),
                    reaches(options.neutral_max_overlap)) ||
        inDontCareRegion(d.box, frame.calibration, frame.dont_care))
      continue;  // on a real object, a neutral one, or in a DontCare region: not a false positive
    TrainingExample e = extractor.cut(
        *cloud, d.box.center(), static_cast<float>(extractor.bins().heading(d.orientation_bin)), -1,
        ExampleSource::kMinedNegative, frame_index);
    e.score = d.score;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace pcl_vote3deep
