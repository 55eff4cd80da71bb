// HybridDataset: KITTI data sets of hybrid frames (see the header).
#include "pcl_vote3deep/simulation/hybrid_dataset.h"

#include <utility>

#include "pcl_vote3deep/simulation/kitti_dataset_writer.h"

namespace pcl_vote3deep {

HybridDataset::HybridDataset(const std::string& background_dir, const SimulationConfig& config,
                             const KittiCalibration& default_calib, const HybridParameters& params)
    : source_(background_dir), default_calib_(default_calib), generator_(config, params) {}

const std::string& HybridDataset::backgroundId(int frame) const {
  const auto& ids = source_.ids();
  return ids[static_cast<std::size_t>(frame) % ids.size()];
}

HybridFrame HybridDataset::produce(std::uint64_t seed, int frame, KittiCalibration* calib) const {
  const std::string& id = backgroundId(frame);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  source_.loadCloud(id, cloud);
  const std::vector<KittiObject> labels =
      source_.loadLabels(id).value_or(std::vector<KittiObject>{});
  const KittiCalibration c = source_.loadCalibration(id).value_or(default_calib_);
  if (calib) *calib = c;
  return generator_.generate(cloud, labels, c, seed, frame);
}

DatasetProgress HybridDataset::write(const std::string& out_dir, const DatasetRunOptions& options,
                                     std::uint64_t seed, const ProgressCallback& progress) const {
  const KittiDatasetWriter writer(out_dir, default_calib_);
  return DatasetRunner(writer, options)
      .run(
          [&](int frame) {
            KittiCalibration calib;
            HybridFrame f = produce(seed, frame, &calib);
            // The frame's own calibration goes with it: the real labels refer to it.
            f.frame.calibration = calib;
            return std::move(f.frame);
          },
          progress);
}

}  // namespace pcl_vote3deep
