// KittiObject and label_2 files: KITTI's object label format, 15 fields for ground truth and 16
// (with score) for detection results, every field typed.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// One line of a KITTI label_2 file.  Geometry is in the rectified camera frame (x right,
/// y down, z forward); location is the centre of the box's bottom face.
struct KittiObject {
  std::string type;  ///< Car, Van, Truck, Pedestrian, Person_sitting, Cyclist, Tram, Misc, DontCare
  float truncation = 0.0f;  ///< 0 (fully inside the image) .. 1 (fully outside)
  int occlusion = 0;        ///< 0 visible, 1 partly occluded, 2 largely occluded, 3 unknown
  float alpha = 0.0f;       ///< observation angle, [-pi, pi]
  Eigen::Vector4f bbox{0, 0, 0, 0};  ///< 2D box in image pixels: left, top, right, bottom
  float height = 0.0f, width = 0.0f, length = 0.0f;  ///< 3D box dimensions h, w, l (m)
  Eigen::Vector3f location{0, 0, 0};  ///< bottom-centre x, y, z in camera coordinates (m)
  float rotation_y = 0.0f;            ///< yaw about the camera y axis, [-pi, pi]
  float score = 0.0f;                 ///< detection confidence (results only)
  bool has_score = false;             ///< true for 16-field result lines

  float bboxHeight() const { return bbox[3] - bbox[1]; }
  /// A DontCare region (type compared case-insensitively): an image area the annotators left
  /// unlabelled, with no 3D box.
  bool isDontCare() const;
};

/// A DontCare line over an image box (left, top, right, bottom): KITTI's -1 / -1000 / -10 for
/// the 3D fields and -1 for truncation and occlusion, as the benchmark's own DontCare lines.
KittiObject dontCareLabel(const Eigen::Vector4f& bbox);

/// Parses one label line; file/line are used for the error message.  Throws IoError on a wrong
/// number of fields (must be 15 or 16), a non-numeric / non-finite numeric field, a non-integer
/// occlusion, a negative box dimension (only DontCare may use KITTI's -1) or an inverted 2D box
/// (right < left or bottom < top).
KittiObject parseKittiLabelLine(const std::string& text, const std::string& file = "<string>",
                                int line = 0);

/// Formats one label line (15 fields, or 16 if has_score), KITTI's "%.2f" style.
std::string formatKittiLabelLine(const KittiObject& object);

/// Reads a label_2 file (blank lines skipped).  Throws IoError naming the file and line.
std::vector<KittiObject> readKittiLabels(const std::string& path);

/// Reads a result file: as readKittiLabels, but every line needs its score (16 fields).
std::vector<KittiObject> readKittiResults(const std::string& path);

/// Writes a label_2 file.  Throws IoError if it cannot be written completely.
void writeKittiLabels(const std::string& path, const std::vector<KittiObject>& objects);

}  // namespace pcl_vote3deep
