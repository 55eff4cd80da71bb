// DatasetRunner: produces an N-frame KITTI data set with any frame producer (fully simulated
// frames, or hybrid frames on real backgrounds), in parallel over frames with OpenMP, skipping
// frames that are already complete (resume), and reporting progress (frame i/N, rate, ETA).
// Resume is guarded by a manifest (KittiDatasetWriter::kManifestName) recording the settings a
// folder was made with: a folder made with other settings, or holding frames but no manifest
// (e.g. real KITTI), is refused unless overwrite is set.  A frame whose producer throws IoError
// (a bad background scan) is recorded in failures and skipped; the run goes on.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/kitti_dataset_writer.h"

namespace pcl_vote3deep {

struct DatasetProgress {
  int finished = 0;  ///< frames done so far (written + skipped)
  int written = 0;   ///< frames produced in this run
  int skipped = 0;   ///< frames found complete and skipped
  int total = 0;
  double elapsed_s = 0.0;
  double frames_per_s = 0.0;  ///< written frames per wall-clock second
  double eta_s = 0.0;
  std::size_t points = 0;  ///< points written in this run
  int redone = 0;          ///< frames whose files were present but not whole, produced again
  /// Frames skipped because their producer threw IoError: (frame index, message naming the file).
  std::vector<std::pair<int, std::string>> failures;
};

/// Must be thread-safe: called concurrently for distinct frame indices.
using FrameProducer = std::function<SimulatedFrame(int frame)>;
/// Called from one thread at a time (serialised), after each frame.
using ProgressCallback = std::function<void(const DatasetProgress&)>;

struct DatasetRunOptions {
  int num_frames = 0;
  int threads = 1;               ///< OpenMP threads across frames (<= 0: OpenMP default)
  double train_fraction = 0.8;   ///< ImageSets split
  std::uint64_t split_seed = 0;  ///< shuffle seed of the split
  /// JSON object of the settings frames depend on (seed, config, calibration, backgrounds, ...).
  /// Non-empty: compared with the folder's manifest before anything is written (see above).
  std::string manifest;
  /// Settings differ / foreign frames: remove the folder's frame files and regenerate.
  bool overwrite = false;
};

class DatasetRunner {
 public:
  DatasetRunner(const KittiDatasetWriter& writer, const DatasetRunOptions& options);

  /// Produces every incomplete frame in [0, num_frames), writes ImageSets (without failed
  /// frames), returns the final progress.  IoError from a producer: the frame is recorded in
  /// failures and skipped (progress is reported too).  Any other exception stops the run and is
  /// rethrown (frames already written stay valid).  Throws IoError naming the manifest on a
  /// settings mismatch (see above).
  DatasetProgress run(const FrameProducer& producer,
                      const ProgressCallback& progress = ProgressCallback()) const;

 private:
  const KittiDatasetWriter& writer_;
  DatasetRunOptions options_;
};

}  // namespace pcl_vote3deep
