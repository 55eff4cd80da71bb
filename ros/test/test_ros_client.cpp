// The client side of the ros_node and ros_nodelet tests (run_ros_test.sh starts rosmaster and
// the node): publishes KITTI frame 000000 as sensor_msgs/PointCloud2 on `points`, in two field
// layouts, and checks that the node's `detections` equal the library's detections on the same
// cloud, and that they and `detections/markers` carry the input's frame_id and stamp.
#include <gtest/gtest.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#include <visualization_msgs/MarkerArray.h>
#include <vote3deep_ros/DetectionArray.h>

#include <cstring>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "point_field.h"

namespace {

const std::string kData = VOTE3DEEP_DATA_DIR;

pcl::PointCloud<pcl::PointXYZI>::Ptr frame() {
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  pcl_vote3deep::loadVelodyneBin(kData + "/kitti_sample/velodyne/000000.bin", *cloud);
  return cloud;
}

/// The library on the same cloud, set up as vote3deep_detect does by default (no calibration):
/// the models' own defaults (configureFromModels), their refinements included.
std::vector<pcl_vote3deep::Detection> libraryDetections(
    const pcl::PointCloud<pcl::PointXYZI>::Ptr& cloud) {
  pcl_vote3deep::Vote3DeepDetector<pcl::PointXYZI> detector;
  for (const char* name : {"car", "cyclist", "pedestrian"})
    detector.addModel(pcl_vote3deep::loadModel(kData + "/models/" + name + ".v3dmodel"));
  detector.setInputCloud(cloud);
  std::vector<pcl_vote3deep::Detection> out;
  detector.detect(out);
  return out;
}

/// x, y, z as float64 after an 8-bit ring and a float32 intensity first, padding between and a
/// float32 time after: a layout unlike PCL's PointXYZI.
sensor_msgs::PointCloud2 foreignLayout(const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  using sensor_msgs::PointField;
  sensor_msgs::PointCloud2 msg;
  auto field = [&](const char* name, std::uint32_t offset, std::uint8_t type) {
    vote3deep_ros_test::addPointField(msg, name, offset, type);
  };
  field("ring", 0, PointField::UINT8);
  field("intensity", 4, PointField::FLOAT32);
  field("x", 8, PointField::FLOAT64);
  field("y", 16, PointField::FLOAT64);
  field("z", 24, PointField::FLOAT64);
  field("time", 36, PointField::FLOAT32);
  msg.point_step = 40;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(cloud.size());
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = false;
  msg.data.assign(msg.row_step, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* p = msg.data.data() + i * msg.point_step;
    const double xyz[3] = {cloud[i].x, cloud[i].y, cloud[i].z};
    p[0] = static_cast<std::uint8_t>(i % 64);
    std::memcpy(p + 4, &cloud[i].intensity, 4);
    std::memcpy(p + 8, xyz, 24);
  }
  return msg;
}

struct Received {
  std::vector<vote3deep_ros::DetectionArray> detections;
  std::vector<visualization_msgs::MarkerArray> markers;
};

TEST(RosNode, PublishesTheLibrarysDetectionsInTheInputsFrame) {
  ros::NodeHandle nh;
  Received got;
  ros::Subscriber detections_sub = nh.subscribe<vote3deep_ros::DetectionArray>(
      "detections", 10,
      [&](const vote3deep_ros::DetectionArray::ConstPtr& m) { got.detections.push_back(*m); });
  ros::Subscriber markers_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "detections/markers", 10,
      [&](const visualization_msgs::MarkerArray::ConstPtr& m) { got.markers.push_back(*m); });
  ros::Publisher points_pub = nh.advertise<sensor_msgs::PointCloud2>("points", 1);

  // The node is up once it has subscribed to points and we to its outputs.
  const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(90);
  while (ros::ok() &&
         (points_pub.getNumSubscribers() == 0 || detections_sub.getNumPublishers() == 0 ||
          markers_sub.getNumPublishers() == 0)) {
    ASSERT_LT(ros::WallTime::now(), connect_deadline) << "the node did not connect";
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }

  const pcl::PointCloud<pcl::PointXYZI>::Ptr cloud = frame();
  const std::vector<pcl_vote3deep::Detection> expected = libraryDetections(cloud);
  ASSERT_GT(expected.size(), 5u);

  sensor_msgs::PointCloud2 pcl_layout;
  pcl::toROSMsg(*cloud, pcl_layout);
  const std::vector<sensor_msgs::PointCloud2> inputs = {pcl_layout, foreignLayout(*cloud)};
  const std::vector<std::string> frames = {"test_velodyne", "test_lidar_foreign"};
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    SCOPED_TRACE(frames[k]);
    sensor_msgs::PointCloud2 msg = inputs[k];
    msg.header.frame_id = frames[k];
    msg.header.stamp = ros::Time(1000 + static_cast<int>(k), 250000000);
    got = Received();
    points_pub.publish(msg);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90);
    while (ros::ok() && (got.detections.empty() || got.markers.empty())) {
      ASSERT_LT(ros::WallTime::now(), deadline) << "no detections came back";
      ros::spinOnce();
      ros::WallDuration(0.02).sleep();
    }
    const vote3deep_ros::DetectionArray& d = got.detections.front();
    EXPECT_EQ(d.header.frame_id, frames[k]);
    EXPECT_EQ(d.header.stamp, msg.header.stamp);
    ASSERT_EQ(d.detections.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const pcl_vote3deep::Detection& e = expected[i];
      const vote3deep_ros::Detection& g = d.detections[i];
      const Eigen::Vector3f c = e.box.center();
      EXPECT_EQ(g.class_name, e.class_name) << i;
      EXPECT_EQ(g.score, e.score) << i;
      EXPECT_EQ(g.center.x, c.x()) << i;
      EXPECT_EQ(g.center.y, c.y()) << i;
      EXPECT_EQ(g.center.z, c.z()) << i;
      EXPECT_EQ(g.size.x, e.box.length) << i;
      EXPECT_EQ(g.size.y, e.box.width) << i;
      EXPECT_EQ(g.size.z, e.box.height) << i;
      EXPECT_EQ(g.yaw, e.box.yaw) << i;
      EXPECT_EQ(g.orientation_bin, e.orientation_bin) << i;
    }
    const visualization_msgs::MarkerArray& m = got.markers.front();
    ASSERT_EQ(m.markers.size(), 1 + 2 * expected.size());
    EXPECT_EQ(m.markers.front().action, visualization_msgs::Marker::DELETEALL);
    for (const visualization_msgs::Marker& marker : m.markers) {
      EXPECT_EQ(marker.header.frame_id, frames[k]);
      EXPECT_EQ(marker.header.stamp, msg.header.stamp);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "vote3deep_test_client", ros::init_options::AnonymousName);
  return RUN_ALL_TESTS();
}
