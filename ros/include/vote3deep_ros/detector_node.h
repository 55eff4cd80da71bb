// DetectorNode: the ROS side of vote3deep_ros_node and the Vote3DeepNodelet -- reads the
// parameters, configures a Vote3DeepDetector from the models folder (every default a model file
// gives, through the detector's configureFromModels), subscribes to `points`
// (sensor_msgs/PointCloud2) and publishes `detections` (vote3deep_ros/DetectionArray) and
// `detections/markers` (visualization_msgs/MarkerArray) with each input's header.  Each
// cloud's latency goes to the log (ROS_INFO).  The camera-view restriction is off: the node
// has no calibration and detects all around the sensor, in the input's frame.
//
// Private parameters (~name):
//   models           folder of *.v3dmodel files (default: bundledModelDirectory())
//   classes          comma-separated classes to detect (default: every model in the folder)
//   score_threshold  one threshold for every class (default: each model's own)
//   threads          detector threads (default 0: all cores)
//   crop_box         [xmin, ymin, zmin, xmax, ymax, zmax] in the input frame, metres
//                    (default: the detector's, for a sensor 1.73 m above the road)
//   intensity_field  the PointCloud2 field read as intensity (default: the best of the
//                    library's spellings, pcl_vote3deep::intensityFieldRank: intensity,
//                    scalar_intensity, reflectance, remission, i)
//   intensity_scale  the clouds' full intensity scale (default 1, KITTI reflectance; 255 for
//                    8-bit drivers; 0 or "auto": 255 for a UINT8 field, 65535 for UINT16, else
//                    recognised from the range).  The library's rule applies
//                    (Vote3DeepDetector::setIntensityScale): a cloud off that scale is refused
//                    with an error naming the range seen, not detected on.
//   refine_heading, refine_centre, refine_box  as vote3deep_detect's options (default: the
//                    models' refinements; the bundled ones: the box fit for Car, the centre
//                    refinement for Pedestrian and Cyclist), "none" for the paper's boxes
//   queue_size       subscriber queue (default 1: a slow detector drops stale clouds)
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "vote3deep_ros/point_cloud2_conversion.h"

namespace vote3deep_ros {

class DetectorNode {
 public:
  /// Reads the parameters from `private_nh` and subscribes and advertises on `nh`.  Throws
  /// std::invalid_argument naming the parameter for a bad value, and the library's errors
  /// (naming the file) for a bad models folder.
  DetectorNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

  /// Detects on one cloud and publishes the results; a cloud that cannot be converted (no
  /// intensity field, broken data) or that the detector refuses (intensity off the cloud's
  /// scale) is logged as an error and nothing is published for it.
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg);

 private:
  pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector_;
  std::string intensity_field_;
  float intensity_scale_ = 1.0f;  ///< ~intensity_scale (kAutoIntensityScale for auto)
  ros::Subscriber subscriber_;
  ros::Publisher detections_publisher_, markers_publisher_;
};

}  // namespace vote3deep_ros
