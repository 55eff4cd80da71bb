// toDetectionArray and toMarkerArray: the sensor-frame box of each detection, the input's
// header on every message, a DELETEALL first, a box and a score text per detection.
#include <gtest/gtest.h>

#include <cmath>

#include "pcl_vote3deep/render/bird_eye_view.h"
#include "vote3deep_ros/detection_messages.h"

namespace {

std::vector<pcl_vote3deep::Detection> twoDetections() {
  pcl_vote3deep::Detection car, pedestrian;
  car.class_name = "Car";
  car.score = 1.5f;
  car.box = pcl_vote3deep::OrientedBox::fromCenter({10, -2, -0.9f}, 4.0f, 1.6f, 1.5f, 0.3f);
  car.orientation_bin = 1;
  pedestrian.class_name = "Pedestrian";
  pedestrian.score = 0.75f;
  pedestrian.box = pcl_vote3deep::OrientedBox::fromCenter({5, 3, -0.8f}, 0.8f, 0.6f, 1.7f, -1.2f);
  return {car, pedestrian};
}

std_msgs::Header header() {
  std_msgs::Header h;
  h.frame_id = "os_sensor";
  h.stamp = ros::Time(42, 7);
  h.seq = 3;
  return h;
}

TEST(DetectionMessages, DetectionArrayHoldsTheSensorFrameBoxes) {
  const auto detections = twoDetections();
  const vote3deep_ros::DetectionArray a = vote3deep_ros::toDetectionArray(header(), detections);
  EXPECT_EQ(a.header.frame_id, "os_sensor");
  EXPECT_EQ(a.header.stamp, ros::Time(42, 7));
  ASSERT_EQ(a.detections.size(), 2u);
  EXPECT_EQ(a.detections[0].class_name, "Car");
  EXPECT_EQ(a.detections[0].score, 1.5f);
  EXPECT_FLOAT_EQ(a.detections[0].center.x, 10.0f);
  EXPECT_FLOAT_EQ(a.detections[0].center.z, -0.9f);
  EXPECT_FLOAT_EQ(a.detections[0].size.x, 4.0f);
  EXPECT_FLOAT_EQ(a.detections[0].size.z, 1.5f);
  EXPECT_FLOAT_EQ(a.detections[0].yaw, 0.3f);
  EXPECT_EQ(a.detections[0].orientation_bin, 1);
  EXPECT_FLOAT_EQ(a.detections[1].yaw, -1.2f);
}

TEST(DetectionMessages, MarkersDeleteThePreviousFrameAndCarryTheHeader) {
  using visualization_msgs::Marker;
  const auto detections = twoDetections();
  const auto m = vote3deep_ros::toMarkerArray(header(), detections);
  ASSERT_EQ(m.markers.size(), 5u);
  EXPECT_EQ(m.markers[0].action, Marker::DELETEALL);
  for (const Marker& marker : m.markers) {
    EXPECT_EQ(marker.header.frame_id, "os_sensor");
    EXPECT_EQ(marker.header.stamp, ros::Time(42, 7));
  }
  const Marker& box = m.markers[1];
  EXPECT_EQ(box.type, Marker::CUBE);
  EXPECT_EQ(box.ns, vote3deep_ros::kBoxMarkerNamespace);
  EXPECT_EQ(box.id, 0);
  EXPECT_NEAR(box.pose.position.x, 10.0, 1e-6);
  EXPECT_NEAR(2 * std::atan2(box.pose.orientation.z, box.pose.orientation.w), 0.3, 1e-6);
  EXPECT_NEAR(box.scale.x, 4.0, 1e-6);
  const pcl_vote3deep::Rgb car = pcl_vote3deep::BirdEyeView::labelColour("Car");
  EXPECT_FLOAT_EQ(box.color.g, car.g / 255.0f);
  const Marker& text = m.markers[2];
  EXPECT_EQ(text.type, Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(text.ns, vote3deep_ros::kScoreMarkerNamespace);
  EXPECT_EQ(text.text, "Car 1.50");
  EXPECT_GT(text.pose.position.z, box.pose.position.z + 0.5 * box.scale.z);
  EXPECT_EQ(m.markers[4].text, "Pedestrian 0.75");
  EXPECT_EQ(m.markers[3].id, 1);
  const pcl_vote3deep::Rgb pedestrian = pcl_vote3deep::BirdEyeView::labelColour("Pedestrian");
  EXPECT_FLOAT_EQ(m.markers[3].color.r, pedestrian.r / 255.0f);
}

TEST(DetectionMessages, NoDetectionsStillClearTheMarkers) {
  const auto m = vote3deep_ros::toMarkerArray(header(), {});
  ASSERT_EQ(m.markers.size(), 1u);
  EXPECT_EQ(m.markers[0].action, visualization_msgs::Marker::DELETEALL);
}

}  // namespace
