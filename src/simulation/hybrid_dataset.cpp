// HybridDataset: KITTI data sets of hybrid frames (see the header).
#include "pcl_vote3deep/simulation/hybrid_dataset.h"

#include <omp.h>

#include <chrono>
#include <exception>
#include <mutex>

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
  const auto t0 = std::chrono::steady_clock::now();
  const KittiDatasetWriter index_writer(out_dir, default_calib_);
  index_writer.removeTemporaryFiles();  // partial files of an interrupted run
  DatasetProgress p;
  p.total = std::max(0, options.num_frames);
  std::vector<int> todo;
  for (int i = 0; i < p.total; ++i) {
    if (index_writer.isFrameComplete(i))
      ++p.skipped;
    else
      todo.push_back(i);
  }
  p.finished = p.skipped;
  std::mutex mutex;
  std::exception_ptr error;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const int n = static_cast<int>(todo.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int k = 0; k < n; ++k) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (error) continue;
    }
    try {
      KittiCalibration calib;
      const HybridFrame f = produce(seed, todo[k], &calib);
      // The frame's own calibration goes with it: the real labels refer to it.
      const KittiDatasetWriter writer(out_dir, calib);
      writer.writeFrame(todo[k], f.frame.cloud, f.frame.labels);
      std::lock_guard<std::mutex> lock(mutex);
      ++p.written;
      ++p.finished;
      p.points += f.frame.cloud.size();
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      p.frames_per_s = p.elapsed_s > 0 ? p.written / p.elapsed_s : 0.0;
      p.eta_s = p.frames_per_s > 0 ? (p.total - p.finished) / p.frames_per_s : 0.0;
      if (progress) progress(p);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  index_writer.writeImageSets(p.total, options.train_fraction, options.split_seed);
  p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace pcl_vote3deep
