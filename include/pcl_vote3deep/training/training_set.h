// TrainingSet: the labelled KITTI-layout frames a class model is trained or validated on --
// one or more data folders (real, simulated or hybrid frames), each with a sampling weight,
// optionally restricted to listed frame ids.  Loading checks everything before training starts
// and throws TrainingDataError naming the file and the problem.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/box_overlap.h"
#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

/// Bad training or validation data: the message names the file (or folder) and the problem.
class TrainingDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the cloud of a training, validation or unlabelled frame (loadPointCloud); throws
/// TrainingDataError naming the file if it cannot be read or holds no point.
void loadTrainingCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// A data folder and its sampling weight (examples of its frames appear `weight` times per
/// epoch on average: floor(weight) copies plus one more with probability frac(weight)).
struct DataFolder {
  std::string path;
  double weight = 1.0;
};

/// One labelled frame.
struct TrainingFrame {
  int folder = 0;          ///< index into TrainingSet::folders()
  std::string id;          ///< frame id (file stem)
  std::string cloud_path;  ///< velodyne file
  std::string label_path;
  double weight = 1.0;  ///< the folder's weight
  KittiCalibration calibration;
  std::vector<KittiObject> labels;   ///< every label of the frame (evaluation ground truth)
  std::vector<OrientedBox> objects;  ///< sensor-frame boxes of the class's labels
  std::vector<int> object_lines;     ///< their line numbers in the label file (1-based)
  /// Sensor-frame boxes of the class's neutral type (Van for Car, Person_sitting for
  /// Pedestrian): with `objects`, the boxes no random negative may overlap.
  std::vector<OrientedBox> neutral;
  /// The DontCare regions of the labels (dont_care_regions.h): no negative is taken inside one.
  std::vector<ImageBox> dont_care;
};

class TrainingSet {
 public:
  /// Lists and checks the frames of folders (KITTI layout: velodyne/, label_2/, calib/) for
  /// class_name.  ids, if given, restricts every folder to the listed frame ids (ids missing from
  /// all folders are an error).  Reads every label and calibration file.  Throws
  /// TrainingDataError for a folder that is missing or not in KITTI layout, a frame without its
  /// label or calib file, unreadable/malformed label or calibration files, a non-positive
  /// weight, or no frames at all (`what` names the set, e.g. "training" or "validation").
  static TrainingSet load(const std::vector<DataFolder>& folders, const std::string& class_name,
                          const std::optional<std::vector<std::string>>& ids,
                          const std::string& what);

  const std::vector<DataFolder>& folders() const { return folders_; }
  const std::vector<TrainingFrame>& frames() const { return frames_; }
  const std::string& className() const { return class_name_; }
  /// The id list it was loaded with (nullopt: every frame of every folder).
  const std::optional<std::vector<std::string>>& ids() const { return ids_; }
  /// Labels of the class over all frames.
  std::size_t objectCount() const;
  /// The label files of frames without a point cloud (label_2/<id>.txt, no velodyne/<id>.*):
  /// not in frames(), for the caller to name.
  const std::vector<std::string>& missingClouds() const { return missing_clouds_; }

 private:
  std::vector<DataFolder> folders_;
  std::vector<TrainingFrame> frames_;
  std::string class_name_;
  std::optional<std::vector<std::string>> ids_;
  std::vector<std::string> missing_clouds_;
};

/// Parses "DIR[:WEIGHT][,DIR[:WEIGHT]...]".  Throws std::invalid_argument for an empty entry or
/// a weight that is not a positive finite number.
std::vector<DataFolder> parseDataFolders(const std::string& spec);
}  // namespace pcl_vote3deep
