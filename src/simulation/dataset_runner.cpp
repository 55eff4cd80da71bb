// DatasetRunner: OpenMP across frames, resume, progress.
#include "pcl_vote3deep/simulation/dataset_runner.h"

#include <omp.h>

#include <chrono>
#include <exception>
#include <mutex>
#include <vector>

namespace pcl_vote3deep {

DatasetRunner::DatasetRunner(const KittiDatasetWriter& writer, const DatasetRunOptions& options)
    : writer_(writer), options_(options) {}

DatasetProgress DatasetRunner::run(const FrameProducer& producer,
                                   const ProgressCallback& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  DatasetProgress p;
  p.total = std::max(0, options_.num_frames);
  writer_.removeTemporaryFiles();  // partial files of an interrupted run
  std::vector<int> todo;
  for (int i = 0; i < p.total; ++i) {
    if (writer_.isFrameComplete(i))
      ++p.skipped;
    else
      todo.push_back(i);
  }
  p.finished = p.skipped;
  std::mutex mutex;
  std::exception_ptr error;
  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  const int n = static_cast<int>(todo.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int k = 0; k < n; ++k) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (error) continue;
    }
    try {
      const SimulatedFrame f = producer(todo[k]);
      writer_.writeFrame(todo[k], f.cloud, f.labels, f.calibration ? &*f.calibration : nullptr);
      std::lock_guard<std::mutex> lock(mutex);
      ++p.written;
      ++p.finished;
      p.points += f.cloud.size();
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
  writer_.writeImageSets(p.total, options_.train_fraction, options_.split_seed);
  p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace pcl_vote3deep
