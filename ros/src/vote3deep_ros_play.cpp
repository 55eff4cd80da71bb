// vote3deep_ros_play: publishes point cloud files (KITTI .bin, .pcd, .ply: loadPointCloud) as
// sensor_msgs/PointCloud2 (x, y, z, intensity as float32) on `points`, to try the node without a
// sensor or a bag, and to measure its latency on known frames (docs/ros.md): with --no-wait at a
// sensor's rate (--rate 10 --duration 20), printing the share of clouds that got detections and
// the latency from stamp to detections.
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "vote3deep_ros/DetectionArray.h"

namespace po = boost::program_options;
namespace app = pcl_vote3deep::app;

namespace {

/// What came back: per detections message, the latency from its stamp to its arrival.
struct Answers {
  std::mutex mutex;
  std::uint32_t count = 0;
  std::vector<double> latency_ms;
  void onDetections(const vote3deep_ros::DetectionArray::ConstPtr& m) {
    const ros::Time now = ros::Time::now();
    std::lock_guard<std::mutex> lock(mutex);
    ++count;
    latency_ms.push_back((now - m->header.stamp).toSec() * 1e3);
  }
  std::uint32_t received() {
    std::lock_guard<std::mutex> lock(mutex);
    return count;
  }
};

int run(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string frame_id = "velodyne", rate_text = "1", wait_text = "30", duration_text,
              scale_text = "1";
  bool no_wait = false;
  po::options_description opts("vote3deep_ros_play CLOUD... [options] [ROS remappings]");
  opts.add_options()("help,h", "this help")(
      "frame-id", po::value(&frame_id)->default_value(frame_id), "header.frame_id of the clouds")(
      "rate", po::value(&rate_text)->default_value(rate_text),
      "clouds per second at most; each waits for the detections of the one before unless "
      "--no-wait")("no-wait", po::bool_switch(&no_wait),
                   "publish at --rate as a sensor does, without waiting for detections; at the "
                   "end print how many clouds got detections and their latency")(
      "duration", po::value(&duration_text),
      "seconds to publish for, the clouds over and over (default: each cloud once)")(
      "intensity-scale", po::value(&scale_text)->default_value(scale_text),
      "multiply the intensities by this before publishing (255: as 8-bit drivers publish)")(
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
  const double duration =
      duration_text.empty() ? 0.0 : app::parseReal("--duration", duration_text, 0.1, 86400);
  const double scale = app::parseReal("--intensity-scale", scale_text, 1e-6, 1e6);

  std::vector<sensor_msgs::PointCloud2> clouds;
  for (const std::string& path : inputs) {
    app::InputScope scope(path);
    pcl::PointCloud<pcl::PointXYZI> cloud;
    pcl_vote3deep::loadPointCloud(path, cloud);
    for (pcl::PointXYZI& p : cloud) p.intensity = static_cast<float>(p.intensity * scale);
    clouds.emplace_back();
    pcl::toROSMsg(cloud, clouds.back());
    clouds.back().header.frame_id = frame_id;
  }

  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("points", 1);
  Answers answers;
  ros::Subscriber sub = nh.subscribe("detections", 1000, &Answers::onDetections, &answers);
  ros::AsyncSpinner spinner(1);  // arrival times not delayed by the publishing loop
  spinner.start();
  const ros::WallTime subscribed_by = ros::WallTime::now() + ros::WallDuration(wait);
  // Without --no-wait the detections are waited for, so their publisher must be there too.
  while (pub.getNumSubscribers() == 0 || (!no_wait && sub.getNumPublishers() == 0)) {
    if (!ros::ok() || ros::WallTime::now() > subscribed_by)
      throw std::runtime_error("no node subscribed to " + pub.getTopic() + " within " + wait_text +
                               " s");
    ros::WallDuration(0.05).sleep();
  }
  ros::WallRate pace(rate);
  std::uint32_t sent = 0;
  const ros::WallTime start = ros::WallTime::now();
  for (std::size_t k = 0; ros::ok(); ++k) {
    if (duration > 0 ? (ros::WallTime::now() - start).toSec() >= duration : k >= clouds.size())
      break;
    sensor_msgs::PointCloud2& msg = clouds[k % clouds.size()];
    msg.header.stamp = ros::Time::now();
    msg.header.seq = sent;
    pub.publish(msg);
    ++sent;
    if (!no_wait) {
      const ros::WallTime answer_by = ros::WallTime::now() + ros::WallDuration(wait);
      while (answers.received() < sent) {
        if (!ros::ok()) return app::kExitError;
        if (ros::WallTime::now() > answer_by)
          throw std::runtime_error("no detections within " + wait_text + " s");
        ros::WallDuration(0.005).sleep();
      }
      std::printf("%s: %u points published, detections received\n",
                  inputs[k % inputs.size()].c_str(), msg.width * msg.height);
    }
    pace.sleep();
  }
  const double seconds = (ros::WallTime::now() - start).toSec();
  if (no_wait) {
    ros::WallDuration(std::min(wait, 5.0)).sleep();  // the last clouds' detections
    std::lock_guard<std::mutex> lock(answers.mutex);
    std::vector<double> sorted = answers.latency_ms;
    std::sort(sorted.begin(), sorted.end());
    const auto at = [&](double q) {
      return sorted.empty()
                 ? 0.0
                 : sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(q * sorted.size()))];
    };
    std::printf(
        "vote3deep_ros_play: %u clouds published in %.1f s (%.1f Hz); detections for %u "
        "(%.1f %%); latency from stamp to detections: median %.1f ms, p10 %.1f, p90 %.1f, max "
        "%.1f\n",
        sent, seconds, sent / seconds, answers.count, 100.0 * answers.count / std::max(1u, sent),
        pcl_vote3deep::median(answers.latency_ms), at(0.1), at(0.9),
        sorted.empty() ? 0.0 : sorted.back());
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "vote3deep_ros_play", ros::init_options::AnonymousName);
  return app::runApp("vote3deep_ros_play", argc, argv, run);
}
