// HybridDataset: a KITTI-format data set of hybrid frames -- simulated objects inserted into the
// real scans of a folder (KITTI layout or plain .bin/.pcd/.ply, labelled or not, read through
// FrameSource).  Frame i uses background ids[i % n] with its own calibration (or the default
// one for folders without calib files), so the written calib/%06d.txt always matches the
// labels; frames are produced in parallel, resumed and reported like fully simulated ones.
#pragma once

#include <cstdint>
#include <string>

#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/simulation/dataset_runner.h"
#include "pcl_vote3deep/simulation/hybrid_frame_generator.h"

namespace pcl_vote3deep {

class HybridDataset {
 public:
  /// Opens the background folder (throws IoError if it holds no clouds).  default_calib is
  /// used for backgrounds without a calib file.
  HybridDataset(const std::string& background_dir, const SimulationConfig& config,
                const KittiCalibration& default_calib,
                const HybridParameters& params = HybridParameters());

  const FrameSource& backgrounds() const { return source_; }
  const HybridFrameGenerator& generator() const { return generator_; }
  std::size_t numBackgrounds() const { return source_.ids().size(); }
  /// Id of the background used by frame i.
  const std::string& backgroundId(int frame) const;

  /// Frame i of the data set with the given seed, and the calibration its labels refer to.
  HybridFrame produce(std::uint64_t seed, int frame, KittiCalibration* calib = nullptr) const;

  /// Writes frames [0, options.num_frames) to out_dir in KITTI's layout (skipping complete
  /// ones), then ImageSets.  Thread-safe production with OpenMP like DatasetRunner.
  DatasetProgress write(const std::string& out_dir, const DatasetRunOptions& options,
                        std::uint64_t seed,
                        const ProgressCallback& progress = ProgressCallback()) const;

 private:
  FrameSource source_;
  KittiCalibration default_calib_;
  HybridFrameGenerator generator_;
};

}  // namespace pcl_vote3deep
