#include "vote3deep_ros/detection_messages.h"

#include <cmath>
#include <cstdio>

#include "pcl_vote3deep/render/bird_eye_view.h"

namespace vote3deep_ros {

DetectionArray toDetectionArray(const std_msgs::Header& header,
                                const std::vector<pcl_vote3deep::Detection>& detections) {
  DetectionArray out;
  out.header = header;
  out.detections.reserve(detections.size());
  for (const pcl_vote3deep::Detection& d : detections) {
    Detection m;
    m.class_name = d.class_name;
    m.score = d.score;
    const Eigen::Vector3f c = d.box.center();
    m.center.x = c.x();
    m.center.y = c.y();
    m.center.z = c.z();
    m.size.x = d.box.length;
    m.size.y = d.box.width;
    m.size.z = d.box.height;
    m.yaw = d.box.yaw;
    m.orientation_bin = d.orientation_bin;
    out.detections.push_back(m);
  }
  return out;
}

visualization_msgs::MarkerArray toMarkerArray(
    const std_msgs::Header& header, const std::vector<pcl_vote3deep::Detection>& detections) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray out;
  Marker clear;
  clear.header = header;
  clear.action = Marker::DELETEALL;
  out.markers.push_back(clear);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const pcl_vote3deep::Detection& d = detections[i];
    const pcl_vote3deep::Rgb rgb = pcl_vote3deep::BirdEyeView::labelColour(d.class_name);
    const Eigen::Vector3f c = d.box.center();
    Marker box;
    box.header = header;
    box.ns = kBoxMarkerNamespace;
    box.id = static_cast<int>(i);
    box.type = Marker::CUBE;
    box.action = Marker::ADD;
    box.pose.position.x = c.x();
    box.pose.position.y = c.y();
    box.pose.position.z = c.z();
    box.pose.orientation.z = std::sin(0.5 * d.box.yaw);
    box.pose.orientation.w = std::cos(0.5 * d.box.yaw);
    box.scale.x = d.box.length;
    box.scale.y = d.box.width;
    box.scale.z = d.box.height;
    box.color.r = rgb.r / 255.0f;
    box.color.g = rgb.g / 255.0f;
    box.color.b = rgb.b / 255.0f;
    box.color.a = 0.5f;
    out.markers.push_back(box);

    Marker text = box;
    text.ns = kScoreMarkerNamespace;
    text.type = Marker::TEXT_VIEW_FACING;
    text.pose.position.z = c.z() + 0.5 * d.box.height + 0.3;
    text.pose.orientation.z = 0.0;
    text.pose.orientation.w = 1.0;
    text.scale.x = text.scale.y = 0.0;
    text.scale.z = 0.5;  // text height (m)
    text.color.a = 1.0f;
    char label[64];
    std::snprintf(label, sizeof(label), " %.2f", d.score);
    text.text = d.class_name + label;
    out.markers.push_back(text);
  }
  return out;
}

}  // namespace vote3deep_ros
