// DetectorNode: the ROS side of vote3deep_ros_node and the Vote3DeepNodelet -- reads the
// parameters into the apps' detector options (detector_options.h: the same checks and
// configuration as vote3deep_detect, each message naming the node parameter), subscribes to
// `points` (sensor_msgs/PointCloud2) and publishes `detections` (vote3deep_ros/DetectionArray)
// and `detections/markers` (visualization_msgs/MarkerArray) with each input's header (or in
// ~target_frame through tf2).  The camera-view restriction is off: the node has no calibration
// and detects all around the sensor.
//
// Keeping up with the sensor: the subscriber callback only hands the cloud to the node's own
// detection thread and returns; the thread always takes the newest cloud, and a cloud replaced
// before the thread took it is dropped and counted (stale), so there is never a backlog.  Counts,
// latency (header stamp to publication) and detector time go to /diagnostics
// (diagnostic_updater) and to the log every ~log_period seconds; the latency is measured from the
// header stamp where that lies less than a minute back, else from the cloud's arrival.  A thread
// watches the ROS master: when it goes away the node logs it, and when a master is back (a new
// process) the node registers its topics with it again and logs that.
//
// Private parameters (~name; docs/ros.md):
//   models           folder of *.v3dmodel files (default: bundledModelDirectory())
//   classes          comma-separated classes to detect (default: every model in the folder)
//   score_threshold  one threshold for every class (default: each model's own)
//   threads          detector threads (default 0: all cores)
//   crop_box         [xmin, ymin, zmin, xmax, ymax, zmax] in the input frame, metres
//   intensity_field  the PointCloud2 field read as intensity (default: the best of the
//                    library's spellings, pcl_vote3deep::intensityFieldRank)
//   intensity_scale  the clouds' full intensity scale (default 1; 255 for 8-bit drivers; 0 or
//                    "auto"); the library's rule applies (Vote3DeepDetector::setIntensityScale)
//   refine_heading, refine_centre, refine_box  as vote3deep_detect's options, "none" for none
//   target_frame     publish the boxes in this frame (tf2), "" (default): the input's frame
//   queue_size       subscriber queue (default 1)
//   log_period       seconds between the log's summary lines (default 5)
// score_threshold, classes and crop_box can be changed while the node runs (dynamic_reconfigure,
// cfg/Vote3Deep.cfg).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <vote3deep_ros/Vote3DeepConfig.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "detector_options.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "vote3deep_ros/point_cloud2_conversion.h"

namespace vote3deep_ros {

/// The node's parameters, read and checked (no ROS master needed for the check).
struct NodeSettings {
  pcl_vote3deep::app::DetectorOptions detector;  ///< names: DetectorOptionNames::rosParameters
  std::string intensity_field, target_frame;
  int queue_size = 1;
  double log_period = 5.0;
};

/// Reads and checks the private parameters.  Throws pcl_vote3deep::app::UsageError (or
/// std::invalid_argument) naming the parameter for a bad value.
NodeSettings readNodeSettings(const ros::NodeHandle& private_nh);

/// Per kind of error, at most one log line every `period` seconds: several kinds of bad cloud
/// arriving together each get their own line.
class ErrorThrottle {
 public:
  explicit ErrorThrottle(double period) : period_(period) {}
  /// Whether an error of `kind` at time `now` (seconds) is to be logged.
  bool allow(const std::string& kind, double now);

 private:
  double period_;
  std::map<std::string, double> last_;
};

class DetectorNode {
 public:
  /// Reads the parameters from `private_nh` and subscribes and advertises on `nh`.  Throws
  /// naming the parameter for a bad value, and the library's errors (naming the file) for a bad
  /// models folder.
  DetectorNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~DetectorNode();
  DetectorNode(const DetectorNode&) = delete;
  DetectorNode& operator=(const DetectorNode&) = delete;

  /// The subscriber's callback: hands the cloud to the detection thread and returns at once; a
  /// cloud still waiting there is dropped (counted as stale).
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg);

 private:
  /// Counts and times since the last summary (window) and since the start (total).
  struct Tally {
    std::uint64_t received = 0, processed = 0, dropped = 0, refused = 0;
    std::vector<double> latency_ms, detector_ms;
  };

  void connect();  ///< advertises and subscribes (again after a master restart)
  void detectionLoop();
  /// Detects on one cloud (arrived: when onCloud took it) and publishes the results.
  void process(const sensor_msgs::PointCloud2ConstPtr& msg,
               std::chrono::steady_clock::time_point arrived);
  void watchLoop();  ///< the master watch, diagnostics and the periodic log line
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  void logSummary();
  void reconfigure(Vote3DeepConfig& config, std::uint32_t level);
  void logError(const std::string& kind, const std::string& text);

  ros::NodeHandle nh_, private_nh_;
  NodeSettings settings_;
  std::mutex detector_mutex_;  ///< detector_, pending_options_
  pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector_;
  std::optional<pcl_vote3deep::app::DetectorOptions> pending_options_;  ///< from reconfigure
  std::string models_text_;

  std::mutex ros_mutex_;  ///< the subscriber, publishers and diagnostics (replaced on reconnect)
  ros::Subscriber subscriber_;
  ros::Publisher detections_publisher_, markers_publisher_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<dynamic_reconfigure::Server<Vote3DeepConfig>> reconfigure_server_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  std::mutex cloud_mutex_;               ///< pending_cloud_, stop_
  std::condition_variable cloud_ready_;  ///< a cloud for the detection thread (or stop_)
  std::condition_variable stopping_;     ///< stop_, for the watch thread
  sensor_msgs::PointCloud2ConstPtr pending_cloud_;
  std::chrono::steady_clock::time_point pending_since_;
  bool stop_ = false;

  std::mutex tally_mutex_;  ///< window_, total_, errors_
  Tally window_, total_;    ///< total_ keeps counts only
  double total_max_latency_ms_ = 0, total_max_detector_ms_ = 0;
  double window_start_ = 0;  ///< wall seconds
  ErrorThrottle errors_{10.0};
  /// The intensity-scale notes already logged (intensityScaleNote): each once per node.
  std::set<std::string> said_intensity_notes_;

  std::thread detection_thread_, watch_thread_;
};

}  // namespace vote3deep_ros
