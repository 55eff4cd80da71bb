// KittiDatasetWriter: writes frames in exactly KITTI's layout -- DIR/velodyne/%06d.bin,
// DIR/label_2/%06d.txt, DIR/calib/%06d.txt and DIR/ImageSets/{train,val}.txt -- each file
// atomically (temporary file + rename), so an interrupted run leaves only whole files and can be
// resumed: a frame is complete when its bin, label and calib files all exist and are whole (the
// .bin a multiple of 16 bytes and, where the manifest recorded it, 16 x its point count; label
// and calib files parse).  The manifest DIR/vote3deep_dataset.json records the settings the
// frames were made with, so a resume never mixes frames of different settings.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// What is on disk for one frame.
enum class FrameState {
  kMissing,   ///< some file absent
  kDamaged,   ///< all present, but one is not whole (truncated .bin, unparsable label/calib)
  kComplete,  ///< all present and whole
};

class KittiDatasetWriter {
 public:
  /// File name of the manifest in the output folder.
  static constexpr const char* kManifestName = "vote3deep_dataset.json";

  /// Creates DIR and its sub-folders.  Throws IoError if they cannot be created.
  KittiDatasetWriter(const std::string& out_dir, const KittiCalibration& calib);

  const std::string& directory() const { return dir_; }
  /// "%06d".
  static std::string frameId(int index);
  std::string velodynePath(int index) const;
  std::string labelPath(int index) const;
  std::string calibPath(int index) const;

  /// See FrameState.
  FrameState frameState(int index) const;
  /// frameState(index) == FrameState::kComplete.
  bool isFrameComplete(int index) const;

  /// Makes the folder this run's: compares `settings` (a JSON object as text) with the
  /// manifest.  Throws IoError naming the manifest if it records other settings (and the first
  /// difference), or naming the folder if it holds frame files but no manifest (not made by this
  /// writer, e.g. real KITTI) -- unless overwrite, which removes the folder's frame files
  /// (velodyne/*.bin, label_2/*.txt, calib/*.txt, ImageSets/*.txt).  Then writes the manifest.
  void claimFolder(const std::string& settings, bool overwrite) const;
  /// Records each complete frame's point count in the manifest (checked on resume).
  void recordFramePoints(int num_frames) const;
  std::string manifestPath() const;
  /// Writes the three files of a frame atomically (thread-safe for distinct indices), with
  /// calib (if given) instead of the writer's calibration.
  void writeFrame(int index, const pcl::PointCloud<pcl::PointXYZI>& cloud,
                  const std::vector<KittiObject>& labels,
                  const KittiCalibration* calib = nullptr) const;
  /// ImageSets/train.txt and val.txt: frames 0..n-1 split by a seeded shuffle,
  /// round(train_fraction * n) for training, then the `missing` frames (failed, not written)
  /// left out.  Ids sorted within each file.
  void writeImageSets(int num_frames, double train_fraction, std::uint64_t seed,
                      const std::set<int>& missing = std::set<int>()) const;

  /// Removes temporary files ("*.tmp.*.partial") an interrupted run left in velodyne/, label_2/,
  /// calib/ and ImageSets/; returns how many.  Call only while no other writer is active.
  std::size_t removeTemporaryFiles() const;

  /// Writes `text` to `path` through path + ".tmp.<unique>.partial" and rename.
  static void writeFileAtomically(const std::string& path, const std::string& text);

 private:
  std::string dir_;
  KittiCalibration calib_;
  mutable std::string settings_;                          // JSON text, "" until claimFolder
  mutable std::map<int, std::uint64_t> recorded_points_;  // from the manifest
};

}  // namespace pcl_vote3deep
