#include "vote3deep_ros/detector_node.h"

#include <chrono>
#include <set>
#include <stdexcept>
#include <vector>

#include "model_directory.h"
#include "pcl_vote3deep/common/number_text.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "vote3deep_ros/detection_messages.h"

namespace vote3deep_ros {

namespace {

namespace app = pcl_vote3deep::app;

/// The parameter `name` of nh as text; numbers and booleans are refused where text is wanted.
std::string textParam(const ros::NodeHandle& nh, const std::string& name,
                      const std::string& fallback) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v)) return fallback;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
    throw std::invalid_argument("~" + name + " is not a string");
  return static_cast<std::string>(v);
}

/// A number parameter (int or double); `fallback` when absent.
double numberParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  throw std::invalid_argument("~" + name + " is not a number");
}

/// ~intensity_scale: a positive number, or 0 / "auto" (kAutoIntensityScale); the detector's
/// setter checks the number.
float intensityScaleParam(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam("intensity_scale", v)) return 1.0f;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    if (static_cast<std::string>(v) == "auto") return pcl_vote3deep::kAutoIntensityScale;
    throw std::invalid_argument("~intensity_scale '" + static_cast<std::string>(v) +
                                "' is neither a number nor auto");
  }
  return static_cast<float>(numberParam(nh, "intensity_scale", 1.0));
}

double milliseconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

}  // namespace

DetectorNode::DetectorNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  std::string models_dir = textParam(private_nh, "models", "");
  if (models_dir.empty()) models_dir = pcl_vote3deep::bundledModelDirectory();
  const std::string classes = textParam(private_nh, "classes", "");
  std::set<std::string> wanted;
  if (!classes.empty())
    for (const std::string& c : app::parseNameList("~classes", classes)) wanted.insert(c);
  const std::vector<pcl_vote3deep::Model> models = app::loadModelDirectory(models_dir, wanted);
  detector_.setModels(models);  // configureFromModels: thresholds, NMS overlaps, orientations
  // The refinements default to the models' (configureFromModels); a parameter set overrides.
  if (private_nh.hasParam("refine_heading"))
    detector_.setHeadingRefinement(
        app::parseRefinedClasses("~refine_heading", textParam(private_nh, "refine_heading", "")));
  if (private_nh.hasParam("refine_centre"))
    detector_.setCentreRefinement(
        app::parseRefinedClasses("~refine_centre", textParam(private_nh, "refine_centre", "")));
  if (private_nh.hasParam("refine_box")) {
    detector_.setBoxFit(
        app::parseRefinedClasses("~refine_box", textParam(private_nh, "refine_box", "")));
    pcl_vote3deep::supplyDefaultBoxFitPriors(detector_);  // KITTI's sizes, models without one
  }
  const double threads = numberParam(private_nh, "threads", 0);
  if (!(threads >= 0 && threads <= 1024 && threads == static_cast<int>(threads)))
    throw std::invalid_argument("~threads is not an integer in [0, 1024]");
  detector_.setNumThreads(static_cast<int>(threads));
  if (private_nh.hasParam("score_threshold")) {
    const float t = static_cast<float>(numberParam(private_nh, "score_threshold", 0));
    for (const pcl_vote3deep::Model& m : models)
      detector_.setScoreThreshold(m.metadata.class_name, t);
  }
  if (private_nh.hasParam("crop_box")) {
    std::vector<double> c;
    if (!private_nh.getParam("crop_box", c) || c.size() != 6)
      throw std::invalid_argument("~crop_box is not a list [xmin, ymin, zmin, xmax, ymax, zmax]");
    for (int a = 0; a < 3; ++a)
      if (!(c[a] <= c[a + 3]))
        throw std::invalid_argument("~crop_box: a minimum exceeds its maximum");
    detector_.setCropBox(Eigen::Vector3d(c[0], c[1], c[2]).cast<float>(),
                         Eigen::Vector3d(c[3], c[4], c[5]).cast<float>());
  }
  intensity_field_ = textParam(private_nh, "intensity_field", "");
  intensity_scale_ = intensityScaleParam(private_nh);
  try {
    detector_.setIntensityScale(intensity_scale_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("~intensity_scale: " + std::string(e.what()));
  }
  const double queue = numberParam(private_nh, "queue_size", 1);
  if (!(queue >= 1 && queue <= 1000))
    throw std::invalid_argument("~queue_size is not in [1, 1000]");

  std::string names;
  for (const pcl_vote3deep::Model& m : models) names += " " + m.metadata.class_name;
  ROS_INFO_STREAM("vote3deep: models from "
                  << models_dir << ":" << names << "; intensity scale "
                  << (intensity_scale_ == pcl_vote3deep::kAutoIntensityScale
                          ? std::string("auto")
                          : pcl_vote3deep::numberText(intensity_scale_)));
  detections_publisher_ = nh.advertise<DetectionArray>("detections", 1);
  markers_publisher_ = nh.advertise<visualization_msgs::MarkerArray>("detections/markers", 1);
  subscriber_ = nh.subscribe("points", static_cast<std::uint32_t>(queue), &DetectorNode::onCloud,
                             this, ros::TransportHints().tcpNoDelay());
}

void DetectorNode::onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  const auto start = std::chrono::steady_clock::now();
  DetectorCloud input;
  std::vector<pcl_vote3deep::Detection> detections;
  auto converted = start;
  try {
    input = toDetectorCloud(*msg, intensity_field_);
    converted = std::chrono::steady_clock::now();
    detector_.setIntensityScale(cloudIntensityScale(intensity_scale_, input));
    detector_.setInputCloud(input.cloud);
    detector_.detect(detections);  // throws for intensities off the cloud's scale
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM_THROTTLE(10, "vote3deep: cloud in frame '"
                                      << msg->header.frame_id << "' not detected on: " << e.what()
                                      << " (node parameter: ~intensity_scale)");
    return;
  }
  const auto detected = std::chrono::steady_clock::now();
  detections_publisher_.publish(toDetectionArray(msg->header, detections));
  markers_publisher_.publish(toMarkerArray(msg->header, detections));
  const auto published = std::chrono::steady_clock::now();
  ROS_INFO(
      "vote3deep: cloud %u in '%s': %zu points (%zu in the crop volume), %zu detections, "
      "%.1f ms (conversion %.1f, detector %.1f, publishing %.1f)",
      msg->header.seq, msg->header.frame_id.c_str(), input.cloud->size(),
      detector_.getLastTiming().input_points, detections.size(), milliseconds(published - start),
      milliseconds(converted - start), milliseconds(detected - converted),
      milliseconds(published - detected));
}

}  // namespace vote3deep_ros
