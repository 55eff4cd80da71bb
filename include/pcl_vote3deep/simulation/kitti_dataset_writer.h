// KittiDatasetWriter: writes frames in exactly KITTI's layout -- DIR/velodyne/%06d.bin,
// DIR/label_2/%06d.txt, DIR/calib/%06d.txt and DIR/ImageSets/{train,val}.txt -- each file
// atomically (temporary file + rename), so an interrupted run leaves only whole files and can be
// resumed: a frame is complete when its bin, label and calib files all exist.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/io/kitti_calibration.h"
#include "pcl_vote3deep/io/kitti_label.h"

namespace pcl_vote3deep {

class KittiDatasetWriter {
 public:
  /// Creates DIR and its sub-folders.  Throws IoError if they cannot be created.
  KittiDatasetWriter(const std::string& out_dir, const KittiCalibration& calib);

  const std::string& directory() const { return dir_; }
  /// "%06d".
  static std::string frameId(int index);
  std::string velodynePath(int index) const;
  std::string labelPath(int index) const;
  std::string calibPath(int index) const;

  /// True if the frame's bin, label and calib files all exist.
  bool isFrameComplete(int index) const;
  /// Writes the three files of a frame atomically (thread-safe for distinct indices), with
  /// calib (if given) instead of the writer's calibration.
  void writeFrame(int index, const pcl::PointCloud<pcl::PointXYZI>& cloud,
                  const std::vector<KittiObject>& labels,
                  const KittiCalibration* calib = nullptr) const;
  /// ImageSets/train.txt and val.txt: frames 0..n-1 split by a seeded shuffle,
  /// round(train_fraction * n) for training.  Ids sorted within each file.
  void writeImageSets(int num_frames, double train_fraction, std::uint64_t seed) const;

  /// Removes temporary files ("*.tmp.*.partial") an interrupted run left in velodyne/, label_2/,
  /// calib/ and ImageSets/; returns how many.  Call only while no other writer is active.
  std::size_t removeTemporaryFiles() const;

  /// Writes `text` to `path` through path + ".tmp.<unique>.partial" and rename.
  static void writeFileAtomically(const std::string& path, const std::string& text);

 private:
  std::string dir_;
  KittiCalibration calib_;
};

}  // namespace pcl_vote3deep
