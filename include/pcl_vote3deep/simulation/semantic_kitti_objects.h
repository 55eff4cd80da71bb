// SemanticKittiObjects: the instances of a SemanticKITTI scan (kitti/semantic_kitti_labels.h) as
// KITTI-convention objects -- a sensor-frame box fitted to each instance's points, its occlusion,
// truncation, KITTI label and difficulty estimated from the scan, and its points kept as they
// are -- for the object bank (real objects at every range) and as ground truth of real 360° scans.
//
// Box: the detector's own box fit (detection/box_fit.h) with the class's KITTI label convention
// as its prior (Car, Pedestrian, Cyclist).  The heading is searched over the whole half turn by
// refineHeading's closeness criterion on the instance's lower points (its rectangle is the same
// a quarter turn on, so the fit runs at both, keeping the lower boxFitCost: which axis is the
// length is the prior's choice); the direction along the heading cannot be told from parked
// objects' points and is left as the search finds it.  The bottom is the local ground: the median
// height of the scan's ground-class points (road, sidewalk, parking, terrain, ...) near the
// instance, else its lowest point. Types without a prior (Van) get the box of their points' extents
// at the closeness heading.
//
// Occlusion: every ray of a spinning LiDAR returns at most one point, so within the object's
// angular footprint (the azimuth and elevation spans of its box's corners seen from the sensor)
// the returns of the instance are its visible part and the non-ground returns nearer than its
// nearest point (by more than the tolerance) hide it: visible fraction = instance returns /
// (instance returns + hiding returns), occlusion level as the simulator's labeller maps it
// (KittiLabeler::occlusionLevel).  Truncation: the share of the box's elevation span outside the
// scan's vertical field of view (the elevations of its points), and for objects in the camera's
// view at least the image truncation of their label.  Difficulty: KITTI's (easy, moderate, hard
// or none) of the label as the camera would see the object at its range, turned to straight
// ahead (the object bank inserts objects at their range inside the camera's view).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/box_fit.h"
#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/kitti/semantic_kitti_labels.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/object_bank.h"

namespace pcl_vote3deep {

struct SemanticKittiObjectParameters {
  int min_points = 1;           ///< instances with fewer points are not objects
  float ground_radius = 1.5f;   ///< ground points this far (m) around the instance's extent
  int min_ground_points = 5;    ///< fewer: the bottom is the instance's lowest point
  float hide_tolerance = 0.3f;  ///< a return nearer by more than this (m) hides the object
  /// The heading is fitted to the points this close above the bottom (m; all of them when fewer
  /// than fit.heading.min_points are): a car's roof returns fill its footprint and blur its L.
  float heading_band = 1.0f;
  BoxFitOptions fit;            ///< the box fit (fit.heading is set per instance)
  LabelingParameters labeling;  ///< occlusion levels, label limits (KittiLabeler)
};

struct SemanticKittiObject {
  std::string type;               ///< KITTI type (semanticKittiObjectType)
  std::uint16_t semantic = 0;     ///< SemanticKITTI class of the instance's points
  std::uint16_t instance = 0;     ///< instance id
  pcl::Indices indices;           ///< its points in the scan, scan order
  OrientedBox box;                ///< fitted box, sensor frame
  float visible_fraction = 1.0f;  ///< as in the file comment
  int occlusion = 0;              ///< 0, 1 or 2 (KittiLabeler::occlusionLevel)
  float truncation = 0.0f;        ///< 0..1, as in the file comment
  bool in_camera_view = false;    ///< the box projects into the camera's image (calibration given)
  KittiObject label;              ///< camera-frame label (2D box only where in_camera_view)
  int difficulty = -1;            ///< 0 easy, 1 moderate, 2 hard (the easiest it counts in), -1
  /// Ground-plane distance of the box centre from the sensor (m).
  float range() const;
};

/// The box fitted to an instance's `points` (sensor frame) as in the file comment, with the
/// prior of `type` (kittiLabelConvention) or, without one, the points' extents; `ground` the
/// bottom where known (params: heading_band, fit).  Throws std::invalid_argument for no finite
/// point.
OrientedBox fitInstanceBox(
    const std::vector<Eigen::Vector3f>& points, const std::string& type,
    std::optional<float> ground,
    const SemanticKittiObjectParameters& params = SemanticKittiObjectParameters());

/// Every instance of a KITTI type in one scan (points with instance 0 or of classes without a
/// KITTI type are no object), in order of (semantic class, instance id).  `calib` places the
/// camera for the labels, the camera view and the difficulty (defaultKittiCalibration() for
/// scans without one).  Throws std::invalid_argument when labels and cloud differ in size.
std::vector<SemanticKittiObject> semanticKittiObjects(
    const pcl::PointCloud<pcl::PointXYZI>& cloud,
    const std::vector<SemanticKittiPointLabel>& labels, const KittiCalibration& calib,
    const SemanticKittiObjectParameters& params = SemanticKittiObjectParameters());

/// The object as an object bank's entry: its type, difficulty, box, label and its own points.
BankObject bankObjectOf(const SemanticKittiObject& object,
                        const pcl::PointCloud<pcl::PointXYZI>& cloud, const std::string& id);

/// Adds the objects of scans `ids` of a SemanticKITTI folder (every labelled scan when `ids` is
/// empty) to `bank` (ObjectBank::addObject: its types and minimum points).  Returns how many
/// were kept.  Throws IoError naming the file for an unreadable scan or label file, or the
/// folder for an id it does not hold.
int addSemanticKittiScans(
    ObjectBank& bank, const std::string& dir, const std::vector<std::string>& ids,
    const KittiCalibration& calib,
    const SemanticKittiObjectParameters& params = SemanticKittiObjectParameters());

}  // namespace pcl_vote3deep
