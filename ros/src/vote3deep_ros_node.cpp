// vote3deep_ros_node: the ROS 1 node -- `points` (sensor_msgs/PointCloud2) in, `detections`
// (vote3deep_ros/DetectionArray) and `detections/markers` (visualization_msgs/MarkerArray) out.
// Parameters: include/vote3deep_ros/detector_node.h; docs/ros.md.
#include <ros/ros.h>

#include <cstdio>
#include <exception>

#include "vote3deep_ros/detector_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "vote3deep");
  try {
    ros::NodeHandle nh, private_nh("~");
    vote3deep_ros::DetectorNode node(nh, private_nh);
    ros::spin();
  } catch (const pcl_vote3deep::app::UsageError& e) {
    // A bad parameter, as the apps' usage errors: exit 2.
    std::fprintf(stderr, "vote3deep_ros_node: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vote3deep_ros_node: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
