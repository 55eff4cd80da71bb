// ObjectBank: every labelled object of real frames -- its LiDAR points, sensor-frame box, class,
// KITTI difficulty and label -- kept to be inserted into other scans (ObjectBankInserter).  For a
// spinning LiDAR an object turned about the sensor's vertical axis at the same range returns
// the same rings, and its mirror image across the x-z plane is as valid a scan, so each real
// object yields many physically consistent positives (placedBankObject).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

struct ObjectBankParameters {
  /// Label types kept (KITTI's names).
  std::vector<std::string> types{"Car", "Pedestrian", "Cyclist"};
  /// Points this close above the box bottom are ground, not object (m): they stay in the scan.
  float ground_clearance = 0.15f;
  /// The box is grown by this much (m) to take the points on its faces.
  float margin = 0.05f;
  /// Objects with fewer points are not kept.
  int min_points = 10;
};

struct BankObject {
  std::string type;       ///< KITTI type
  int difficulty = -1;    ///< 0 easy, 1 moderate, 2 hard (the easiest it counts in), -1 none
  OrientedBox box;        ///< sensor frame of the scan it came from
  KittiObject label;      ///< the real label line
  std::string source_id;  ///< frame id it came from
  pcl::PointCloud<pcl::PointXYZI> points;  ///< its returns, sensor frame
};

class ObjectBank {
 public:
  explicit ObjectBank(const ObjectBankParameters& params = ObjectBankParameters())
      : params_(params) {}

  const ObjectBankParameters& getParameters() const { return params_; }
  const std::vector<BankObject>& objects() const { return objects_; }
  std::size_t size() const { return objects_.size(); }
  bool empty() const { return objects_.empty(); }

  /// Adds the labelled objects of one frame (labels of the kept types with a 3D box, boxes in
  /// the sensor frame through calib).  Returns how many were kept.
  int addFrame(const pcl::PointCloud<pcl::PointXYZI>& cloud, const std::vector<KittiObject>& labels,
               const KittiCalibration& calib, const std::string& id);

  /// Adds one object made elsewhere (e.g. a SemanticKITTI instance, bankObjectOf) if its type is
  /// kept and it has at least min_points points.  Returns whether it was kept.
  bool addObject(BankObject object);

  /// Adds every labelled frame of a folder (FrameSource; frames without labels or calibration
  /// are skipped).  Throws IoError for an unreadable cloud, label or calibration file.
  int addFrames(const FrameSource& source);

  /// The points of the bank object for `box` in `cloud`: inside the box grown by margin, above
  /// its bottom by ground_clearance.
  pcl::PointCloud<pcl::PointXYZI> pointsInBox(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                              const OrientedBox& box) const;

 private:
  ObjectBankParameters params_;
  std::vector<BankObject> objects_;
};

/// A bank object moved for insertion: mirrored across the x-z plane first when `mirror`
/// (y -> -y, heading -> -heading), then turned by `angle` about the sensor's vertical axis (range
/// and elevation of every point kept), then lifted by dz (to the new place's ground).
BankObject placedBankObject(const BankObject& object, float angle, bool mirror, float dz);

}  // namespace pcl_vote3deep
