// DatasetRunner: OpenMP across frames, resume, progress.
#include "pcl_vote3deep/simulation/dataset_runner.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <set>
#include <vector>

namespace pcl_vote3deep {

DatasetRunner::DatasetRunner(const KittiDatasetWriter& writer, const DatasetRunOptions& options)
    : writer_(writer), options_(options) {}

DatasetProgress DatasetRunner::run(const FrameProducer& producer,
                                   const ProgressCallback& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  DatasetProgress p;
  p.total = std::max(0, options_.num_frames);
  if (!options_.manifest.empty()) writer_.claimFolder(options_.manifest, options_.overwrite);
  writer_.removeTemporaryFiles();  // partial files of an interrupted run
  std::vector<int> todo;
  for (int i = 0; i < p.total; ++i) {
    const FrameState state = writer_.frameState(i);
    if (state == FrameState::kComplete) {
      ++p.skipped;
    } else {
      if (state == FrameState::kDamaged) ++p.redone;
      todo.push_back(i);
    }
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
    } catch (const IoError& e) {
      // A bad input of this frame (e.g. its background scan): name it, skip it, go on.
      std::lock_guard<std::mutex> lock(mutex);
      p.failures.emplace_back(todo[k], e.what());
      ++p.finished;
      if (progress) progress(p);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  std::sort(p.failures.begin(), p.failures.end());
  std::set<int> missing;
  for (const auto& f : p.failures) missing.insert(f.first);
  writer_.writeImageSets(p.total, options_.train_fraction, options_.split_seed, missing);
  writer_.recordFramePoints(p.total);
  p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace pcl_vote3deep
