// FrameSource: one way to read a data set, whether a KITTI-layout folder (velodyne/, label_2/,
// calib/, ImageSets/) or a plain folder of .pcd/.ply/.bin clouds.  Frames are listed by id
// (the file stem), sorted; labels and calibration are optional per frame.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <optional>
#include <string>
#include <vector>

#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// A folder entry that cannot be read as a cloud: a symbolic link loop (any name) or a
/// dangling link named like a cloud.
struct UnreadableEntry {
  std::string path;
  std::string message;  ///< e.g. "is a symbolic link loop"
};

class FrameSource {
 public:
  /// Opens dir.  KITTI layout if dir/velodyne exists, else every .bin/.pcd/.ply in dir.
  /// Throws IoError if dir does not exist (naming a link loop as one) or holds no clouds;
  /// unreadable entries do not stop the listing (unreadableEntries()).
  explicit FrameSource(const std::string& dir);

  bool isKittiLayout() const { return kitti_; }
  const std::string& directory() const { return dir_; }
  /// Frame ids, sorted.
  const std::vector<std::string>& ids() const { return ids_; }
  /// Entries of the cloud folder skipped as unreadable, sorted by path; the caller names them.
  const std::vector<UnreadableEntry>& unreadableEntries() const { return unreadable_; }
  /// Ids listed in dir/ImageSets/<split>.txt (or a path to such a file); throws IoError naming
  /// the file and line if it is missing, names an unknown frame or lists a frame twice.
  std::vector<std::string> splitIds(const std::string& split) const;

  std::string cloudPath(const std::string& id) const;
  /// label_2/<id>.txt / calib/<id>.txt paths ("" for a plain folder).
  std::string labelPath(const std::string& id) const;
  std::string calibPath(const std::string& id) const;

  CloudLoadStats loadCloud(const std::string& id, pcl::PointCloud<pcl::PointXYZI>& cloud) const;
  /// Labels of a frame, or nullopt if the frame has no label file.
  std::optional<std::vector<KittiObject>> loadLabels(const std::string& id) const;
  /// Calibration of a frame, or nullopt if the frame has no calib file.
  std::optional<KittiCalibration> loadCalibration(const std::string& id) const;

 private:
  std::string dir_;
  bool kitti_ = false;
  std::vector<std::string> ids_;
  std::vector<std::string> cloud_paths_;
  std::vector<UnreadableEntry> unreadable_;
};

}  // namespace pcl_vote3deep
