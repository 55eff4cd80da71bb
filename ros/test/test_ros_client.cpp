// The client side of the ros_node and ros_nodelet tests (run_ros_test.sh starts rosmaster and
// the node): publishes KITTI frame 000000 as sensor_msgs/PointCloud2 on `points`, in two field
// layouts, and checks that the node's `detections` equal the library's detections on the same
// cloud, and that they and `detections/markers` carry the input's frame_id and stamp.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/client.h>
#include <gtest/gtest.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <vote3deep_ros/DetectionArray.h>
#include <vote3deep_ros/Vote3DeepConfig.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/common/order_statistics.h"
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

/// Waits until `pub` has a subscriber and each of `subs` a publisher.
void waitForNode(const ros::Publisher& pub, const std::vector<const ros::Subscriber*>& subs) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90);
  for (;;) {
    bool up = pub.getNumSubscribers() > 0;
    for (const ros::Subscriber* s : subs) up = up && s->getNumPublishers() > 0;
    if (up || !ros::ok()) return;
    ASSERT_LT(ros::WallTime::now(), deadline) << "the node did not connect";
    ros::WallDuration(0.05).sleep();
  }
}

/// The bundled full 360-degree KITTI scans (data/kitti_sample, data/kitti_extra) as PointCloud2.
std::vector<sensor_msgs::PointCloud2> bundledScans() {
  std::vector<std::string> files;
  for (const char* dir : {"/kitti_sample/velodyne", "/kitti_extra/velodyne"})
    for (const auto& e : std::filesystem::directory_iterator(kData + dir))
      if (e.path().extension() == ".bin") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<sensor_msgs::PointCloud2> out;
  for (const std::string& f : files) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    pcl_vote3deep::loadVelodyneBin(f, cloud);
    out.emplace_back();
    pcl::toROSMsg(cloud, out.back());
    out.back().header.frame_id = "velodyne";
  }
  return out;
}

/// The last status of the node's diagnostics task, as key -> value.
struct Diagnostics {
  std::mutex mutex;
  std::map<std::string, std::string> values;
  int updates = 0;
  void onArray(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    for (const diagnostic_msgs::DiagnosticStatus& s : m->status)
      if (s.name.find("vote3deep detector") != std::string::npos) {
        std::lock_guard<std::mutex> lock(mutex);
        values.clear();
        for (const diagnostic_msgs::KeyValue& kv : s.values) values[kv.key] = kv.value;
        ++updates;
      }
  }
  double number(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = values.find(key);
    EXPECT_NE(it, values.end()) << "no diagnostic value '" << key << "'";
    return it == values.end() ? -1.0 : std::atof(it->second.c_str());
  }
};

// Issue 35 item 4: real 360-degree scans at 10 Hz (VOTE3DEEP_RATE_SECONDS, default 20 s) to the
// node.  Asserted is the mechanism, not a speed: every cloud that reached the node is processed,
// dropped as stale or refused (counted, in /diagnostics); the newest cloud is always detected on;
// and no latency exceeds what one cloud in progress plus the cloud's own detection can take
// (twice the node's longest detector time, plus a second for transport and conversion), which a
// backlog would break.  The processed share and the latency are printed (and measured with the
// machine in docs/ros.md by ros/bench/ros_rate_benchmark.sh).
TEST(RosRate, KeepsUpAtTenHertzWithoutBacklog) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<double> latency_ms;
  std::vector<ros::Time> stamps;
  ros::Subscriber detections_sub = nh.subscribe<vote3deep_ros::DetectionArray>(
      "detections", 1000, [&](const vote3deep_ros::DetectionArray::ConstPtr& m) {
        const ros::Time now = ros::Time::now();
        std::lock_guard<std::mutex> lock(mutex);
        latency_ms.push_back((now - m->header.stamp).toSec() * 1e3);
        stamps.push_back(m->header.stamp);
      });
  Diagnostics diagnostics;
  ros::Subscriber diagnostics_sub =
      nh.subscribe("/diagnostics", 100, &Diagnostics::onArray, &diagnostics);
  ros::Publisher points_pub = nh.advertise<sensor_msgs::PointCloud2>("points", 1);
  ros::AsyncSpinner spinner(2);  // receive times not delayed by the publishing loop
  spinner.start();
  waitForNode(points_pub, {&detections_sub, &diagnostics_sub});
  std::vector<sensor_msgs::PointCloud2> scans = bundledScans();
  ASSERT_GE(scans.size(), 10u);

  const char* seconds_env = std::getenv("VOTE3DEEP_RATE_SECONDS");
  const double seconds = seconds_env ? std::atof(seconds_env) : 20.0;
  const int n = static_cast<int>(std::lround(10.0 * seconds));
  ros::WallRate rate(10.0);
  ros::Time last_stamp;
  for (int k = 0; k < n && ros::ok(); ++k) {
    sensor_msgs::PointCloud2& msg = scans[static_cast<std::size_t>(k) % scans.size()];
    msg.header.stamp = last_stamp = ros::Time::now();
    points_pub.publish(msg);
    rate.sleep();
  }
  // The newest cloud is never dropped: its detections come.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!stamps.empty() && stamps.back() == last_stamp) break;
    }
    ASSERT_LT(ros::WallTime::now(), deadline) << "the last cloud's detections did not come";
    ros::WallDuration(0.05).sleep();
  }
  // A diagnostics update after the last detection (published every second).
  const int seen = diagnostics.updates;
  while (diagnostics.updates < seen + 2) {
    ASSERT_LT(ros::WallTime::now(), deadline + ros::WallDuration(10)) << "no diagnostics";
    ros::WallDuration(0.05).sleep();
  }
  const double received = diagnostics.number("clouds received");
  const double processed = diagnostics.number("clouds processed");
  const double dropped = diagnostics.number("clouds dropped (stale)");
  const double refused = diagnostics.number("clouds refused");
  const double detector_max = diagnostics.number("detector max (ms)");
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(refused, 0);
  // The callback never blocks, so the subscriber's queue of one loses (almost) nothing.
  EXPECT_GE(received, 0.95 * n);
  EXPECT_LE(received, n);
  EXPECT_EQ(processed + dropped + refused, received);
  EXPECT_EQ(static_cast<double>(stamps.size()), processed);
  for (std::size_t i = 1; i < stamps.size(); ++i)
    EXPECT_GT(stamps[i], stamps[i - 1]) << "detections out of order (an old cloud after a newer)";
  const double bound = 2.0 * detector_max + 1000.0;
  const double worst = *std::max_element(latency_ms.begin(), latency_ms.end());
  EXPECT_LE(worst, bound) << "a backlog: latency beyond one cloud in progress plus its own";
  std::printf(
      "RosRate: %d clouds published at 10 Hz for %.0f s: %.0f received, %.0f processed (%.1f %%), "
      "%.0f dropped (stale); latency median %.1f ms, max %.1f ms (bound %.1f ms); detector max "
      "%.1f ms\n",
      n, seconds, received, processed, 100.0 * processed / n, dropped,
      pcl_vote3deep::median(latency_ms), worst, bound, detector_max);
}

/// A cloud of `points` KITTI points in PCL's layout with the given field changes.
sensor_msgs::PointCloud2 pclLayout(const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(cloud, msg);
  msg.header.frame_id = "velodyne";
  return msg;
}

// Issue 37 rows 5, 9, 15, 17: several kinds of bad cloud within a few seconds.  The node logs
// each kind (throttled per kind, not one line for all), the ~intensity_scale hint only on the
// intensity error; run_ros_test.sh bad_clouds checks its log.
TEST(RosBadClouds, EachKindIsLogged) {
  ros::NodeHandle nh;
  ros::Publisher points_pub = nh.advertise<sensor_msgs::PointCloud2>("points", 10);
  ros::Subscriber detections_sub = nh.subscribe<vote3deep_ros::DetectionArray>(
      "detections", 10,
      boost::function<void(const vote3deep_ros::DetectionArray::ConstPtr&)>(
          [](const vote3deep_ros::DetectionArray::ConstPtr&) {}));
  waitForNode(points_pub, {&detections_sub});
  const pcl::PointCloud<pcl::PointXYZI>::Ptr cloud = frame();
  pcl::PointCloud<pcl::PointXYZI> small(*cloud);
  small.resize(2000);
  small.width = 2000;
  std::vector<sensor_msgs::PointCloud2> bad;
  {  // 0-255 intensity as UINT8 (the node's ~intensity_scale is 1 in this test)
    sensor_msgs::PointCloud2 m;
    using sensor_msgs::PointField;
    vote3deep_ros_test::addPointField(m, "x", 0, PointField::FLOAT32);
    vote3deep_ros_test::addPointField(m, "y", 4, PointField::FLOAT32);
    vote3deep_ros_test::addPointField(m, "z", 8, PointField::FLOAT32);
    vote3deep_ros_test::addPointField(m, "intensity", 12, PointField::UINT8);
    m.point_step = 16;
    m.width = static_cast<std::uint32_t>(small.size());
    m.height = 1;
    m.row_step = m.point_step * m.width;
    m.data.assign(m.row_step, 0);
    for (std::size_t i = 0; i < small.size(); ++i) {
      std::memcpy(m.data.data() + i * 16, &small[i].x, 12);
      m.data[i * 16 + 12] = static_cast<std::uint8_t>(std::lround(small[i].intensity * 255));
    }
    m.header.frame_id = "uint8_intensity";
    bad.push_back(m);
  }
  {
    sensor_msgs::PointCloud2 m = pclLayout(small);
    m.row_step -= 4;
    m.header.frame_id = "short_row_step";
    bad.push_back(m);
  }
  {
    sensor_msgs::PointCloud2 m = pclLayout(small);
    m.point_step = 0;
    m.header.frame_id = "point_step_zero";
    bad.push_back(m);
  }
  {
    sensor_msgs::PointCloud2 m = pclLayout(small);
    sensor_msgs::PointField f = m.fields[0];  // x again, at y's offset
    f.offset = 4;
    m.fields.push_back(f);
    m.header.frame_id = "two_x";
    bad.push_back(m);
  }
  {
    sensor_msgs::PointCloud2 m = pclLayout(small);
    for (sensor_msgs::PointField& f : m.fields)
      if (f.name == "intensity") f.datatype = 9;
    m.header.frame_id = "datatype_9";
    bad.push_back(m);
  }
  {  // int32 millimetres
    sensor_msgs::PointCloud2 m;
    using sensor_msgs::PointField;
    vote3deep_ros_test::addPointField(m, "x", 0, PointField::INT32);
    vote3deep_ros_test::addPointField(m, "y", 4, PointField::INT32);
    vote3deep_ros_test::addPointField(m, "z", 8, PointField::INT32);
    vote3deep_ros_test::addPointField(m, "intensity", 12, PointField::FLOAT32);
    m.point_step = 16;
    m.width = static_cast<std::uint32_t>(cloud->size());
    m.height = 1;
    m.row_step = m.point_step * m.width;
    m.data.assign(m.row_step, 0);
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const std::int32_t mm[3] = {static_cast<std::int32_t>(std::lround((*cloud)[i].x * 1000)),
                                  static_cast<std::int32_t>(std::lround((*cloud)[i].y * 1000)),
                                  static_cast<std::int32_t>(std::lround((*cloud)[i].z * 1000))};
      std::memcpy(m.data.data() + i * 16, mm, 12);
      std::memcpy(m.data.data() + i * 16 + 12, &(*cloud)[i].intensity, 4);
    }
    m.header.frame_id = "int32_millimetres";
    bad.push_back(m);
  }
  for (sensor_msgs::PointCloud2& m : bad) {
    m.header.stamp = ros::Time::now();
    points_pub.publish(m);
    ros::spinOnce();
    ros::WallDuration(1.0).sleep();  // each reaches the node's detection thread
  }
  ros::WallDuration(2.0).sleep();
}

/// Publishes clouds and waits for the detections with each one's stamp (callbacks on an
/// AsyncSpinner, so the dynamic_reconfigure client's updates arrive too).
class Exchange {
 public:
  Exchange() : spinner_(2) {
    sub_ = nh_.subscribe<vote3deep_ros::DetectionArray>(
        "detections", 100,
        boost::function<void(const vote3deep_ros::DetectionArray::ConstPtr&)>(
            [this](const vote3deep_ros::DetectionArray::ConstPtr& m) {
              std::lock_guard<std::mutex> lock(mutex_);
              got_.push_back(*m);
            }));
    pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points", 1);
    spinner_.start();
    waitForNode(pub_, {&sub_});
  }
  /// The node's detections for `cloud` (fails the test after 90 s).
  vote3deep_ros::DetectionArray detect(sensor_msgs::PointCloud2 cloud) {
    cloud.header.stamp = ros::Time(2000 + ++count_, 0);
    pub_.publish(cloud);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90);
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const vote3deep_ros::DetectionArray& d : got_)
          if (d.header.stamp == cloud.header.stamp) return d;
      }
      ros::WallDuration(0.02).sleep();
    }
    ADD_FAILURE() << "no detections came back";
    return {};
  }

 private:
  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_;
  ros::Subscriber sub_;
  ros::Publisher pub_;
  std::mutex mutex_;
  std::vector<vote3deep_ros::DetectionArray> got_;
  int count_ = 0;
};

// Issue 36 item 3: threshold, classes and crop changed while the node runs (dynamic_reconfigure;
// before it, `rosparam set ~score_threshold 0` changed nothing).  A bad class list is refused and
// the settings before it stay.
TEST(RosReconfigure, ThresholdClassesAndCropChangeWhileTheNodeRuns) {
  Exchange exchange;
  const pcl::PointCloud<pcl::PointXYZI>::Ptr cloud = frame();
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(*cloud, msg);
  msg.header.frame_id = "velodyne";
  const std::vector<pcl_vote3deep::Detection> all = libraryDetections(cloud);
  ASSERT_EQ(exchange.detect(msg).detections.size(), all.size());

  dynamic_reconfigure::Client<vote3deep_ros::Vote3DeepConfig> client("/vote3deep");
  vote3deep_ros::Vote3DeepConfig config;
  ASSERT_TRUE(client.getCurrentConfiguration(config, ros::Duration(30)));
  EXPECT_TRUE(config.model_thresholds);  // the start's settings, not the .cfg defaults
  EXPECT_EQ(config.classes, "");
  EXPECT_EQ(config.crop_x_max, 80.0);

  config.model_thresholds = false;
  config.threshold = 1000.0;
  ASSERT_TRUE(client.setConfiguration(config));
  EXPECT_EQ(exchange.detect(msg).detections.size(), 0u);

  config.model_thresholds = true;
  config.classes = "Car";
  ASSERT_TRUE(client.setConfiguration(config));
  std::size_t cars = 0;
  for (const pcl_vote3deep::Detection& d : all) cars += d.class_name == "Car";
  const vote3deep_ros::DetectionArray only_cars = exchange.detect(msg);
  EXPECT_EQ(only_cars.detections.size(), cars);
  for (const vote3deep_ros::Detection& d : only_cars.detections) EXPECT_EQ(d.class_name, "Car");

  config.classes = "car";  // no such class: refused, Car stays
  client.setConfiguration(config);
  EXPECT_EQ(config.classes, "Car");
  EXPECT_EQ(exchange.detect(msg).detections.size(), cars);

  config.classes = "";
  config.crop_x_max = 0.0;  // only behind the sensor
  ASSERT_TRUE(client.setConfiguration(config));
  const vote3deep_ros::DetectionArray behind = exchange.detect(msg);
  EXPECT_LT(behind.detections.size(), all.size());
  for (const vote3deep_ros::Detection& d : behind.detections) EXPECT_LT(d.center.x, 3.0);
}

// Issue 36 item 3: with ~target_frame the boxes come in that frame through tf2 (here a static
// transform map <- velodyne: a quarter turn and a shift), the centres and headings transformed.
TEST(RosTargetFrame, BoxesArePublishedInTheTargetFrame) {
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(0);
  t.header.frame_id = "map";
  t.child_frame_id = "velodyne";
  t.transform.translation.x = 100.0;
  t.transform.translation.y = -20.0;
  t.transform.translation.z = 1.5;
  t.transform.rotation.z = std::sin(M_PI / 4);  // yaw +90 degrees
  t.transform.rotation.w = std::cos(M_PI / 4);
  broadcaster.sendTransform(t);
  Exchange exchange;
  const pcl::PointCloud<pcl::PointXYZI>::Ptr cloud = frame();
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(*cloud, msg);
  msg.header.frame_id = "velodyne";
  const std::vector<pcl_vote3deep::Detection> expected = libraryDetections(cloud);
  // The node's tf listener takes the latched static transform when it connects.
  ros::WallDuration(3.0).sleep();
  const vote3deep_ros::DetectionArray got = exchange.detect(msg);
  ASSERT_EQ(got.header.frame_id, "map");
  ASSERT_EQ(got.detections.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Eigen::Vector3f c = expected[i].box.center();
    EXPECT_NEAR(got.detections[i].center.x, 100.0 - c.y(), 1e-3) << i;
    EXPECT_NEAR(got.detections[i].center.y, -20.0 + c.x(), 1e-3) << i;
    EXPECT_NEAR(got.detections[i].center.z, 1.5 + c.z(), 1e-3) << i;
    const double turn = std::remainder(got.detections[i].yaw - expected[i].box.yaw, 2 * M_PI);
    EXPECT_NEAR(turn, M_PI / 2, 1e-4) << i;
    EXPECT_EQ(got.detections[i].size.x, expected[i].box.length) << i;
  }
}
}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "vote3deep_test_client", ros::init_options::AnonymousName);
  return RUN_ALL_TESTS();
}
