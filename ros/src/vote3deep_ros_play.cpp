// vote3deep_ros_play: publishes point cloud files (KITTI .bin, .pcd, .ply: loadPointCloud) as
// sensor_msgs/PointCloud2 (x, y, z, intensity as float32) on `points`, to try the node without a
// sensor or a bag, and to measure its latency on known frames (docs/ros.md).
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "vote3deep_ros/DetectionArray.h"

namespace po = boost::program_options;
namespace app = pcl_vote3deep::app;

namespace {

int run(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string frame_id = "velodyne", rate_text = "1", wait_text = "30";
  po::options_description opts("vote3deep_ros_play CLOUD... [options] [ROS remappings]");
  opts.add_options()("help,h", "this help")(
      "frame-id", po::value(&frame_id)->default_value(frame_id), "header.frame_id of the clouds")(
      "rate", po::value(&rate_text)->default_value(rate_text),
      "clouds per second at most; each waits for the detections of the one before")(
      "wait", po::value(&wait_text)->default_value(wait_text),
      "seconds to wait for a subscriber, and for each cloud's detections")(
      "input", po::value(&inputs), "point cloud files (.bin, .pcd, .ply)");
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, opts, pos, vm)) return app::kExitSuccess;
  if (inputs.empty()) throw app::UsageError("no CLOUD given");
  const double rate = app::parseReal("--rate", rate_text, 1e-3, 1e3);
  const double wait = app::parseReal("--wait", wait_text, 0.1, 3600);

  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("points", 1);
  std::uint32_t answered = 0;
  ros::Subscriber sub = nh.subscribe<vote3deep_ros::DetectionArray>(
      "detections", 10, [&](const vote3deep_ros::DetectionArray::ConstPtr&) { ++answered; });
  const ros::WallTime subscribed_by = ros::WallTime::now() + ros::WallDuration(wait);
  while (pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) {
    if (!ros::ok() || ros::WallTime::now() > subscribed_by)
      throw std::runtime_error("no node subscribed to " + pub.getTopic() + " within " + wait_text +
                               " s");
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  ros::WallRate pace(rate);
  std::uint32_t sent = 0;
  for (const std::string& path : inputs) {
    app::InputScope scope(path);
    pcl::PointCloud<pcl::PointXYZI> cloud;
    pcl_vote3deep::loadPointCloud(path, cloud);
    sensor_msgs::PointCloud2 msg;
    pcl::toROSMsg(cloud, msg);
    msg.header.frame_id = frame_id;
    msg.header.stamp = ros::Time::now();
    pub.publish(msg);
    ++sent;
    const ros::WallTime answer_by = ros::WallTime::now() + ros::WallDuration(wait);
    while (answered < sent) {
      if (!ros::ok()) return app::kExitError;
      if (ros::WallTime::now() > answer_by)
        throw std::runtime_error("no detections within " + wait_text + " s");
      ros::spinOnce();
      ros::WallDuration(0.005).sleep();
    }
    std::printf("%s: %zu points published, detections received\n", path.c_str(), cloud.size());
    pace.sleep();
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "vote3deep_ros_play", ros::init_options::AnonymousName);
  return app::runApp("vote3deep_ros_play", argc, argv, run);
}
