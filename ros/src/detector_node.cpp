#include "vote3deep_ros/detector_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <ros/master.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "pcl_vote3deep/common/number_text.h"
#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "usable_points_warning.h"
#include "vote3deep_ros/detection_messages.h"

namespace vote3deep_ros {

namespace {

namespace app = pcl_vote3deep::app;
using Clock = std::chrono::steady_clock;

/// The parameter `name` of nh as text; numbers and booleans are refused where text is wanted.
std::string textParam(const ros::NodeHandle& nh, const std::string& name,
                      const std::string& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
    throw app::UsageError("~" + name + " is not a string");
  return static_cast<std::string>(v);
}

/// A number parameter (int or double); `fallback` when absent.
double numberParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  throw app::UsageError("~" + name + " is not a number");
}

/// ~intensity_scale: a positive number, or 0 / "auto" (kAutoIntensityScale); the detector's
/// setter checks the number.
float intensityScaleParam(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam("intensity_scale", v)) return pcl_vote3deep::kAutoIntensityScale;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    if (static_cast<std::string>(v) == "auto") return pcl_vote3deep::kAutoIntensityScale;
    throw app::UsageError("~intensity_scale '" + static_cast<std::string>(v) +
                          "' is neither a number nor auto");
  }
  return static_cast<float>(numberParam(nh, "intensity_scale", 0.0));
}

/// ~crop_box: six numbers, as a list of ints or doubles ("[-80, -80, -3, 80, 80, 1]" is a list
/// of ints to the parameter server) or as the text "_crop_box:=[...]" gives on the node's
/// command line.
std::array<double, 6> cropParam(const ros::NodeHandle& nh) {
  const std::string usage = "~crop_box is not a list [xmin, ymin, zmin, xmax, ymax, zmax]";
  XmlRpc::XmlRpcValue v;
  nh.getParam("crop_box", v);
  std::vector<double> c;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::string text;
    for (const char ch : static_cast<std::string>(v))
      if (ch != '[' && ch != ']' && ch != ' ') text += ch;
    c = app::parseRealList("~crop_box", text);
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int a = 0; a < v.size(); ++a) {
      if (v[a].getType() == XmlRpc::XmlRpcValue::TypeInt)
        c.push_back(static_cast<int>(v[a]));
      else if (v[a].getType() == XmlRpc::XmlRpcValue::TypeDouble)
        c.push_back(static_cast<double>(v[a]));
      else
        throw app::UsageError(usage);
    }
  }
  if (c.size() != 6) throw app::UsageError(usage);
  return {c[0], c[1], c[2], c[3], c[4], c[5]};
}

double milliseconds(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

double wallSeconds() { return ros::WallTime::now().toSec(); }

/// The classes text ("Car,Cyclist") of a class set.
std::string classesText(const std::set<std::string>& classes) {
  return app::joinNames(std::vector<std::string>(classes.begin(), classes.end()));
}

/// The master's process id, or nothing when no master answers.
std::optional<int> masterPid() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getPid", args, result, payload, false)) return std::nullopt;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeInt) return std::nullopt;
  return static_cast<int>(payload);
}

/// The detections moved into another frame by `t` (a rigid transform): centres transformed,
/// headings turned by the transform's rotation of the heading vector (boxes stay upright: the
/// detector's boxes turn about z only).
void transformDetections(const geometry_msgs::TransformStamped& t,
                         std::vector<pcl_vote3deep::Detection>& detections) {
  const auto& q = t.transform.rotation;
  const Eigen::Quaternionf rotation(static_cast<float>(q.w), static_cast<float>(q.x),
                                    static_cast<float>(q.y), static_cast<float>(q.z));
  const Eigen::Vector3f shift(static_cast<float>(t.transform.translation.x),
                              static_cast<float>(t.transform.translation.y),
                              static_cast<float>(t.transform.translation.z));
  for (pcl_vote3deep::Detection& d : detections) {
    const Eigen::Vector3f centre = rotation * d.box.center() + shift;
    const Eigen::Vector3f heading =
        rotation * Eigen::Vector3f(std::cos(d.box.yaw), std::sin(d.box.yaw), 0.0f);
    d.box = pcl_vote3deep::OrientedBox::fromCenter(
        centre, d.box.length, d.box.width, d.box.height,
        pcl_vote3deep::wrapAngle(std::atan2(heading.y(), heading.x())));
  }
}

}  // namespace

NodeSettings readNodeSettings(const ros::NodeHandle& nh) {
  NodeSettings s;
  app::DetectorOptions& o = s.detector;
  o.names = app::DetectorOptionNames::rosParameters();
  o.models_dir = textParam(nh, "models", "");
  const std::string classes = textParam(nh, "classes", "");
  if (!classes.empty())
    for (const std::string& c : app::parseNameList("~classes", classes)) o.classes.insert(c);
  if (nh.hasParam("refine_heading")) o.refine_heading = textParam(nh, "refine_heading", "");
  if (nh.hasParam("refine_centre")) o.refine_centre = textParam(nh, "refine_centre", "");
  if (nh.hasParam("refine_box")) o.refine_box = textParam(nh, "refine_box", "");
  const double threads = numberParam(nh, "threads", 0);
  if (!(threads >= 0 && threads <= 1024 && threads == static_cast<int>(threads)))
    throw app::UsageError("~threads is not an integer in [0, 1024]");
  o.threads = static_cast<int>(threads);
  if (nh.hasParam("score_threshold")) o.threshold = numberParam(nh, "score_threshold", 0);
  if (nh.hasParam("crop_box")) {
    o.crop = cropParam(nh);
  }
  o.intensity_scale = intensityScaleParam(nh);
  s.intensity_field = textParam(nh, "intensity_field", "");
  s.target_frame = textParam(nh, "target_frame", "");
  const double queue = numberParam(nh, "queue_size", 1);
  if (!(queue >= 1 && queue <= 1000 && queue == static_cast<int>(queue)))
    throw app::UsageError("~queue_size is not an integer in [1, 1000]");
  s.queue_size = static_cast<int>(queue);
  s.log_period = numberParam(nh, "log_period", 5.0);
  if (!(s.log_period >= 0.1 && s.log_period <= 3600))
    throw app::UsageError("~log_period is not a number of seconds in [0.1, 3600]");
  return s;
}

bool ErrorThrottle::allow(const std::string& kind, double now) {
  const auto it = last_.find(kind);
  if (it != last_.end() && now - it->second < period_) return false;
  last_[kind] = now;
  return true;
}

DetectorNode::DetectorNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh), settings_(readNodeSettings(private_nh)) {
  const std::vector<pcl_vote3deep::Model> models = app::loadDetectorModels(settings_.detector);
  app::configureDetector(detector_, models, settings_.detector);
  for (const pcl_vote3deep::Model& m : models) models_text_ += " " + m.metadata.class_name;
  const float scale = settings_.detector.intensity_scale;
  ROS_INFO_STREAM("vote3deep: models from "
                  << settings_.detector.modelDirectory() << ":" << models_text_
                  << "; intensity scale "
                  << (scale == pcl_vote3deep::kAutoIntensityScale
                          ? std::string("auto")
                          : pcl_vote3deep::numberText(scale))
                  << (settings_.target_frame.empty()
                          ? std::string()
                          : "; boxes published in frame '" + settings_.target_frame + "'"));
  if (!settings_.target_frame.empty()) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh_);
  }
  window_start_ = wallSeconds();
  detection_thread_ = std::thread(&DetectorNode::detectionLoop, this);
  connect();
  watch_thread_ = std::thread(&DetectorNode::watchLoop, this);
}

DetectorNode::~DetectorNode() {
  {
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    stop_ = true;
  }
  cloud_ready_.notify_all();
  stopping_.notify_all();
  if (watch_thread_.joinable()) watch_thread_.join();
  if (detection_thread_.joinable()) detection_thread_.join();
}

void DetectorNode::connect() {
  std::lock_guard<std::mutex> lock(ros_mutex_);
  subscriber_.shutdown();
  detections_publisher_.shutdown();
  markers_publisher_.shutdown();
  updater_.reset();
  detections_publisher_ = nh_.advertise<DetectionArray>("detections", 1);
  markers_publisher_ = nh_.advertise<visualization_msgs::MarkerArray>("detections/markers", 1);
  updater_ =
      std::make_unique<diagnostic_updater::Updater>(nh_, private_nh_, private_nh_.getNamespace());
  updater_->setHardwareID("none");
  updater_->add("vote3deep detector", this, &DetectorNode::diagnose);
  // The reconfigure server registers its services and reads its state on creation; after a
  // master restart the callback keeps the settings in use (see reconfigure).
  reconfigure_server_.reset();
  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<Vote3DeepConfig>>(private_nh_);
  reconfigure_server_->setCallback(
      [this](Vote3DeepConfig& config, std::uint32_t level) { reconfigure(config, level); });
  subscriber_ = nh_.subscribe("points", static_cast<std::uint32_t>(settings_.queue_size),
                              &DetectorNode::onCloud, this, ros::TransportHints().tcpNoDelay());
}

void DetectorNode::onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  bool replaced = false;
  {
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    replaced = static_cast<bool>(pending_cloud_);
    pending_cloud_ = msg;
    pending_since_ = Clock::now();
  }
  cloud_ready_.notify_one();
  std::lock_guard<std::mutex> lock(tally_mutex_);
  ++window_.received;
  ++total_.received;
  if (replaced) {
    ++window_.dropped;
    ++total_.dropped;
  }
}

void DetectorNode::detectionLoop() {
  for (;;) {
    sensor_msgs::PointCloud2ConstPtr msg;
    Clock::time_point arrived;
    {
      std::unique_lock<std::mutex> lock(cloud_mutex_);
      cloud_ready_.wait(lock, [this] { return stop_ || pending_cloud_; });
      if (stop_) return;
      msg.swap(pending_cloud_);
      arrived = pending_since_;
    }
    process(msg, arrived);
  }
}

void DetectorNode::logError(const std::string& kind, const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(tally_mutex_);
    ++window_.refused;
    ++total_.refused;
    if (!errors_.allow(kind, wallSeconds())) return;
  }
  ROS_ERROR_STREAM(text);
}

void DetectorNode::process(const sensor_msgs::PointCloud2ConstPtr& msg, Clock::time_point arrived) {
  const auto start = Clock::now();
  DetectorCloud input;
  std::vector<pcl_vote3deep::Detection> detections;
  auto converted = start;
  std::size_t remain = 0;
  const std::string where = "vote3deep: cloud in frame '" + msg->header.frame_id + "'";
  try {
    input = toDetectorCloud(*msg, settings_.intensity_field);
  } catch (const PointCloud2Error& e) {
    logError("PointCloud2 " + e.kind(), where + " not read: " + e.what());
    return;
  }
  converted = Clock::now();
  {
    std::lock_guard<std::mutex> lock(detector_mutex_);
    try {
      if (pending_options_) {
        app::DetectorOptions o = *pending_options_;
        pending_options_.reset();
        const std::vector<pcl_vote3deep::Model> models = app::loadDetectorModels(o);
        pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> next;
        app::configureDetector(next, models, o);  // throws before anything changes
        app::configureDetector(detector_, models, o);
        settings_.detector = o;
      }
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM(
          "vote3deep: reconfiguration refused, the settings before it stay: " << e.what());
    }
    try {
      detector_.setIntensityScale(settings_.detector.intensity_scale);
      detector_.setIntensityFieldScale(input.type_full_scale);  // what the datatype proves
      detector_.setInputCloud(input.cloud);
      detector_.detect(detections);  // throws for intensities off the cloud's scale
      const std::string note =
          pcl_vote3deep::intensityScaleNote(detector_.getLastIntensityScale(),
                                            detector_.getModels().front().metadata.intensity_scale);
      if (!note.empty() && said_intensity_notes_.insert(note).second)
        ROS_INFO_STREAM("vote3deep: " << where << ": " << note
                                      << " (node parameter: ~intensity_scale)");
    } catch (const std::exception& e) {
      // The library's intensity errors name the scale option; only they get the node's hint.
      const std::string what = e.what();
      const bool intensity = what.find("intensity") != std::string::npos;
      logError(intensity ? "intensity" : "detector",
               where + " not detected on: " + what +
                   (intensity ? " (node parameter: ~intensity_scale)" : ""));
      return;
    }
    remain = detector_.getLastTiming().input_points;
  }
  if (const std::optional<std::string> w = app::usablePointsWarning(
          input.cloud->size(), input.non_finite, input.cloud->size() - input.non_finite - remain,
          remain, false)) {
    std::lock_guard<std::mutex> lock(tally_mutex_);
    if (errors_.allow("usable points", wallSeconds())) ROS_WARN_STREAM(where + ": " + *w);
  }
  const auto detected = Clock::now();
  std_msgs::Header header = msg->header;
  if (!settings_.target_frame.empty() && settings_.target_frame != header.frame_id) {
    try {
      transformDetections(tf_buffer_->lookupTransform(settings_.target_frame, header.frame_id,
                                                      header.stamp, ros::Duration(0.1)),
                          detections);
      header.frame_id = settings_.target_frame;
    } catch (const tf2::TransformException& e) {
      logError("tf2", where + ": no transform to ~target_frame '" + settings_.target_frame +
                          "': " + e.what());
      return;
    }
  }
  {
    std::lock_guard<std::mutex> lock(ros_mutex_);
    detections_publisher_.publish(toDetectionArray(header, detections));
    markers_publisher_.publish(toMarkerArray(header, detections));
  }
  const auto published = Clock::now();
  // From the stamp (the sensor's time) where it is plausible, else from the cloud's arrival.
  const double stamp_age_ms = (ros::Time::now() - msg->header.stamp).toSec() * 1e3;
  const double latency_ms =
      stamp_age_ms >= 0 && stamp_age_ms < 60e3 ? stamp_age_ms : milliseconds(published - arrived);
  ROS_DEBUG(
      "vote3deep: cloud %u in '%s': %zu points (%zu in the crop volume), %zu detections, "
      "%.1f ms (conversion %.1f, detector %.1f, publishing %.1f), latency %.1f ms",
      msg->header.seq, msg->header.frame_id.c_str(), input.cloud->size(), remain, detections.size(),
      milliseconds(published - start), milliseconds(converted - start),
      milliseconds(detected - converted), milliseconds(published - detected), latency_ms);
  std::lock_guard<std::mutex> lock(tally_mutex_);
  const double detector_ms = milliseconds(detected - converted);
  ++window_.processed;
  ++total_.processed;
  window_.latency_ms.push_back(latency_ms);
  window_.detector_ms.push_back(detector_ms);
  total_max_latency_ms_ = std::max(total_max_latency_ms_, latency_ms);
  total_max_detector_ms_ = std::max(total_max_detector_ms_, detector_ms);
}

void DetectorNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(tally_mutex_);
  const Tally& w = window_;
  const auto ms = [](const std::vector<double>& v, bool max) {
    if (v.empty()) return 0.0;
    return max ? *std::max_element(v.begin(), v.end()) : pcl_vote3deep::median(v);
  };
  if (w.refused > 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "clouds refused (see the log)");
  else if (w.dropped > 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "stale clouds dropped: the detector is slower than the input");
  else if (w.processed == 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "waiting for clouds");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "keeping up");
  status.add("clouds received", total_.received);
  status.add("clouds processed", total_.processed);
  status.add("clouds dropped (stale)", total_.dropped);
  status.add("clouds refused", total_.refused);
  status.add("latency max (ms)", total_max_latency_ms_);
  status.add("detector max (ms)", total_max_detector_ms_);
  status.add("window (s)", wallSeconds() - window_start_);
  status.add("window: clouds received", w.received);
  status.add("window: clouds processed", w.processed);
  status.add("window: clouds dropped (stale)", w.dropped);
  status.add("window: latency median (ms)", ms(w.latency_ms, false));
  status.add("window: latency max (ms)", ms(w.latency_ms, true));
  status.add("window: detector median (ms)", ms(w.detector_ms, false));
  status.add("window: detector max (ms)", ms(w.detector_ms, true));
}

void DetectorNode::logSummary() {
  std::lock_guard<std::mutex> lock(tally_mutex_);
  const Tally& w = window_;
  if (w.received > 0 || w.refused > 0) {
    const double lat = w.latency_ms.empty() ? 0.0 : pcl_vote3deep::median(w.latency_ms);
    const double lat_max =
        w.latency_ms.empty() ? 0.0 : *std::max_element(w.latency_ms.begin(), w.latency_ms.end());
    const double det = w.detector_ms.empty() ? 0.0 : pcl_vote3deep::median(w.detector_ms);
    ROS_INFO(
        "vote3deep: last %.1f s: %llu clouds received, %llu processed, %llu dropped (stale), "
        "%llu refused; latency median %.1f ms (max %.1f), detector median %.1f ms",
        wallSeconds() - window_start_, static_cast<unsigned long long>(w.received),
        static_cast<unsigned long long>(w.processed), static_cast<unsigned long long>(w.dropped),
        static_cast<unsigned long long>(w.refused), lat, lat_max, det);
  }
  window_ = Tally();
  window_start_ = wallSeconds();
}

void DetectorNode::watchLoop() {
  const std::optional<int> first = masterPid();
  int pid = first.value_or(-1);
  bool lost = !first;
  double next_log = wallSeconds() + settings_.log_period, next_check = 0;
  const std::string uri = ros::master::getURI();
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(cloud_mutex_);
      if (stopping_.wait_for(lock, std::chrono::milliseconds(100), [this] { return stop_; }))
        return;
    }
    const double now = wallSeconds();
    {
      std::lock_guard<std::mutex> lock(ros_mutex_);
      if (updater_) updater_->update();  // publishes every ~diagnostic_period (1 s)
    }
    if (now >= next_log) {
      logSummary();
      next_log = now + settings_.log_period;
    }
    if (now < next_check) continue;
    next_check = now + 1.0;
    const std::optional<int> current = masterPid();
    if (!current) {
      if (!lost)
        ROS_WARN_STREAM("vote3deep: the ROS master at " << uri
                                                        << " does not answer; waiting for it "
                                                           "(the node keeps running)");
      lost = true;
    } else if (lost || *current != pid) {
      pid = *current;
      lost = false;
      connect();
      ROS_WARN_STREAM("vote3deep: a ROS master is back at "
                      << uri << " (pid " << pid << "); subscribed to " << nh_.resolveName("points")
                      << " and advertised the detections again");
    }
  }
}

void DetectorNode::reconfigure(Vote3DeepConfig& config, std::uint32_t level) {
  std::lock_guard<std::mutex> lock(detector_mutex_);
  const app::DetectorOptions& current = pending_options_ ? *pending_options_ : settings_.detector;
  if (level == ~0u) {
    // The server's first call (at start, or after a master restart): report the settings in
    // use rather than apply the defaults of the .cfg file.
    config.model_thresholds = !current.threshold;
    config.threshold = current.threshold.value_or(0.0);
    config.classes = classesText(current.classes);
    Eigen::Vector3f lo, hi;
    detector_.getCropBox(lo, hi);
    config.crop_x_min = lo.x();
    config.crop_y_min = lo.y();
    config.crop_z_min = lo.z();
    config.crop_x_max = hi.x();
    config.crop_y_max = hi.y();
    config.crop_z_max = hi.z();
    return;
  }
  app::DetectorOptions next = current;
  next.threshold.reset();
  if (!config.model_thresholds) next.threshold = config.threshold;
  next.classes.clear();
  try {
    if (!config.classes.empty())
      for (const std::string& c : app::parseNameList("~classes", config.classes))
        next.classes.insert(c);
    next.crop = std::array<double, 6>{config.crop_x_min, config.crop_y_min, config.crop_z_min,
                                      config.crop_x_max, config.crop_y_max, config.crop_z_max};
    // Checked here as at start, so the reply says whether it was taken.
    pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> check;
    app::configureDetector(check, app::loadDetectorModels(next), next);
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM(
        "vote3deep: reconfiguration refused, the settings before it stay: " << e.what());
    config.model_thresholds = !current.threshold;
    config.threshold = current.threshold.value_or(0.0);
    config.classes = classesText(current.classes);
    return;
  }
  ROS_INFO_STREAM(
      "vote3deep: reconfigured: score threshold "
      << (next.threshold ? pcl_vote3deep::numberText(*next.threshold) : std::string("the models'"))
      << ", classes " << (next.classes.empty() ? "all" : config.classes) << ", crop volume ["
      << config.crop_x_min << ", " << config.crop_y_min << ", " << config.crop_z_min << ", "
      << config.crop_x_max << ", " << config.crop_y_max << ", " << config.crop_z_max << "]");
  pending_options_ = next;
}

}  // namespace vote3deep_ros
