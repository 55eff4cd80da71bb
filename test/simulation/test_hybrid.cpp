// Hybrid frames: simulated objects inserted into real KITTI scans.  An inserted car must hide
// what lies behind it (no real return survives behind its surface along any ray), get returns
// from rays that had none (sky / no-return firings), match a fully simulated car at the same
// range in point count (within 20%), keep the real labels and be labelled like a simulated one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/realism/realism_statistics.h"
#include "pcl_vote3deep/simulation/background_free_space.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/hybrid_dataset.h"
#include "pcl_vote3deep/simulation/hybrid_frame_generator.h"
#include "pcl_vote3deep/simulation/lidar_simulator.h"
#include "pcl_vote3deep/simulation/object_factory.h"
#include "pcl_vote3deep/simulation/ray_caster.h"
#include "pcl_vote3deep/simulation/sim_random.h"

using namespace pcl_vote3deep;

namespace {

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
const std::string kExtra = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_extra";

struct RealFrame {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<KittiObject> labels;
  KittiCalibration calib;
};

RealFrame loadReal(const std::string& id, const std::string& folder = kSample) {
  FrameSource src(folder);
  RealFrame f;
  src.loadCloud(id, f.cloud);
  f.labels = src.loadLabels(id).value_or(std::vector<KittiObject>{});
  f.calib = src.loadCalibration(id).value();
  return f;
}

SceneObject makeCar(float x, float y, float z, float yaw) {
  VehicleShape shape;  // a mid-size car, 4.2 x 1.75 x 1.5 m
  SceneObject car = ObjectFactory::makeVehicle(shape);
  car.position = Eigen::Vector3f(x, y, z);
  car.yaw = yaw;
  return car;
}

/// A fully simulated car on flat ground at the same pose: its return count with a sensor that
/// fires `azimuth_steps` times per turn.
int fullySimulatedCarPoints(const SceneObject& car, float ground_z, std::uint64_t seed,
                            int azimuth_steps) {
  Scene scene;
  SceneObject ground;
  ground.mesh.addQuad(Eigen::Vector3f(-100, -100, 0), Eigen::Vector3f(100, -100, 0),
                      Eigen::Vector3f(100, 100, 0), Eigen::Vector3f(-100, 100, 0),
                      MaterialId::Asphalt);
  ground.position = Eigen::Vector3f(0, 0, ground_z);
  scene.objects.push_back(ground);
  scene.objects.push_back(car);
  scene.ground_z = ground_z;
  RayCaster caster;
  caster.build(scene);
  SensorParameters sensor;
  sensor.azimuth_steps = azimuth_steps;
  LidarSimulator lidar{Hdl64eSensor(sensor)};
  SimulatedScan scan;
  lidar.scan(caster, scene, seed, scan);
  return scan.object_points[1];
}

}  // namespace

TEST(HybridFrame, InsertedCarHidesWhatLiesBehindIt) {
  const RealFrame real = loadReal("000001");
  HybridFrameGenerator gen;
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(real.cloud));
  // 000001: open road ahead; a car 15 m ahead, slightly left, along the road.
  const float x = 15.0f, y = 3.0f;
  const SceneObject car = makeCar(x, y, ground.localHeight(x, y), 0.0f);
  BackgroundFreeSpace free_space(real.cloud, ground);
  ASSERT_EQ(free_space.obstaclePointsInside(car.labelBox(), 0.2f), 0) << "test pose not free";

  const HybridFrame hf = gen.insert(real.cloud, real.labels, real.calib, {car}, 7, 0);
  ASSERT_EQ(hf.inserted.size(), 1u);
  const InsertedObject& ins = hf.inserted[0];
  EXPECT_GT(hf.removed_points, 100u);  // the road (and beyond) behind and under the car
  EXPECT_GT(ins.returns, 150);
  EXPECT_EQ(hf.frame.cloud.size(), real.cloud.size() - hf.removed_points + hf.added_points);
  EXPECT_EQ(hf.point_source.size(), hf.frame.cloud.size());

  // No surviving real point lies behind the car's surface along its own ray.
  RayCaster caster;
  caster.addMesh(car.worldMesh(), 0);
  caster.commit();
  int behind = 0, real_left = 0;
  for (std::size_t i = 0; i < hf.frame.cloud.size(); ++i) {
    if (hf.point_source[i] != -1) continue;
    ++real_left;
    const Eigen::Vector3f p = hf.frame.cloud[i].getVector3fMap();
    const float r = p.norm();
    const RayHit h = caster.intersect(Eigen::Vector3f::Zero(), p / r, r);
    if (h.hit() && h.t < r - 0.05f) ++behind;
  }
  EXPECT_EQ(behind, 0);
  // Every removed real point was behind the car.
  int removed_behind = 0, removed = 0;
  {
    std::size_t k = 0;  // real points keep their order in the output
    for (std::size_t i = 0; i < real.cloud.size(); ++i) {
      const Eigen::Vector3f p = real.cloud[i].getVector3fMap();
      const bool kept = k < hf.frame.cloud.size() && hf.point_source[k] == -1 &&
                        (hf.frame.cloud[k].getVector3fMap() - p).norm() < 1e-6f;
      if (kept) {
        ++k;
        continue;
      }
      ++removed;
      const float r = p.norm();
      const RayHit h = caster.intersect(Eigen::Vector3f::Zero(), p / r, r + 1.0f);
      if (h.hit() && h.t <= r + gen.parameters().occlusion_tolerance) ++removed_behind;
    }
  }
  EXPECT_EQ(removed, static_cast<int>(hf.removed_points));
  EXPECT_EQ(removed_behind, removed);
  // The inserted returns lie on the car (within range noise).
  for (std::size_t i = 0; i < hf.frame.cloud.size(); ++i) {
    if (hf.point_source[i] != 0) continue;
    EXPECT_TRUE(car.labelBox().contains(hf.frame.cloud[i].getVector3fMap(), 0.15f));
  }
  // Real labels are kept, the car is labelled as a Car like a simulated one.
  ASSERT_GE(hf.frame.labels.size(), real.labels.size() + 1);
  for (std::size_t i = 0; i < real.labels.size(); ++i)
    EXPECT_EQ(formatKittiLabelLine(hf.frame.labels[i]), formatKittiLabelLine(real.labels[i]));
  ASSERT_TRUE(ins.label.has_value());
  EXPECT_EQ(ins.label->type, "Car");
  EXPECT_EQ(ins.label->occlusion, 0);
  std::printf(
      "[hybrid] car at %.1f m: %d returns, %zu real points hidden, %d rays, %d of them "
      "without a real return\n",
      std::hypot(x, y), ins.returns, hf.removed_points, ins.rays_hitting,
      ins.no_return_rays_hitting);
}

TEST(HybridFrame, NoReturnRaysGiveAnObjectInFrontOfTheSkyItsReturns) {
  const RealFrame real = loadReal("000001");
  HybridFrameGenerator gen;
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(real.cloud));
  // A truck-sized box 12 m ahead: its upper part is seen by lasers above the horizon, which
  // return nothing in the real scan (sky); only the recovered no-return rays can hit it.
  VehicleShape shape;
  shape.object_class = ObjectClass::Truck;
  shape.length = 8.0f;
  shape.width = 2.5f;
  shape.height = 3.4f;
  SceneObject truck = ObjectFactory::makeVehicle(shape);
  truck.position = Eigen::Vector3f(14.0f, 5.0f, ground.localHeight(14.0f, 5.0f));
  const HybridFrame hf = gen.insert(real.cloud, real.labels, real.calib, {truck}, 7, 0);
  ASSERT_EQ(hf.inserted.size(), 1u);
  EXPECT_GT(hf.inserted[0].no_return_rays_hitting, 50);
  int above_sensor = 0;
  for (std::size_t i = 0; i < hf.frame.cloud.size(); ++i)
    if (hf.point_source[i] == 0 && hf.frame.cloud[i].z > 0.05f) ++above_sensor;
  EXPECT_GT(above_sensor, 30);
}

TEST(HybridFrame, InsertedCarMatchesFullySimulatedCarPointCount) {
  const RealFrame real = loadReal("000001");
  HybridFrameGenerator gen;
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(real.cloud));
  BackgroundFreeSpace free_space(real.cloud, ground);
  // The fully simulated car is scanned with the firing pattern of the recorded scan: the same
  // number of firings per turn as measured on its rings (KITTI's files: ~2070, i.e. the
  // HDL-64E's ~1.33 M firings/s at 10 Hz), so that both counts see the same sensor.
  BackgroundRayPattern pattern;
  pattern.compute(real.cloud);
  double slots = 0;
  for (const auto& ring : pattern.rings()) slots += ring.slots;
  const int steps = static_cast<int>(std::lround(slots / pattern.rings().size()));
  EXPECT_NEAR(steps, 2070, 40);
  const float poses[][3] = {{10.0f, 4.0f, 0.0f}, {15.0f, 3.0f, 0.3f}, {20.0f, 2.0f, 0.0f}};
  double hybrid_total = 0, sim_total = 0, sim_default_total = 0;
  for (const auto& pose : poses) {
    const float z = ground.localHeight(pose[0], pose[1]);
    const SceneObject car = makeCar(pose[0], pose[1], z, pose[2]);
    ASSERT_EQ(free_space.obstaclePointsInside(car.labelBox(), 0.2f), 0);
    int hybrid = 0, sim = 0, sim_default = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      hybrid += gen.insert(real.cloud, {}, real.calib, {car}, seed, 0).inserted[0].returns;
      sim += fullySimulatedCarPoints(car, z, seed, steps);
      sim_default += fullySimulatedCarPoints(car, z, seed, SensorParameters().azimuth_steps);
    }
    std::printf(
        "[hybrid] car at %.1f m: inserted %.1f returns, fully simulated %.1f (%d firings "
        "per turn), %.1f (default sensor, %d)\n",
        std::hypot(pose[0], pose[1]), hybrid / 3.0, sim / 3.0, steps, sim_default / 3.0,
        SensorParameters().azimuth_steps);
    hybrid_total += hybrid;
    sim_total += sim;
    sim_default_total += sim_default;
  }
  ASSERT_GT(sim_total, 0);
  const double ratio = hybrid_total / sim_total;
  std::printf("[hybrid] inserted / fully simulated point count: %.3f (default sensor: %.3f)\n",
              ratio, hybrid_total / sim_default_total);
  EXPECT_NEAR(ratio, 1.0, 0.2);
}

TEST(HybridFrame, GeneratePlacesObjectsInFreeSpaceReproducibly) {
  const RealFrame real = loadReal("000003");
  HybridParameters params;
  params.min_objects = 4;
  params.max_objects = 4;
  HybridFrameGenerator gen(SimulationConfig(), params);
  const HybridFrame a = gen.generate(real.cloud, real.labels, real.calib, 11, 2);
  const HybridFrame b = gen.generate(real.cloud, real.labels, real.calib, 11, 2);
  ASSERT_TRUE(a.ground_found);
  ASSERT_GE(a.inserted.size(), 2u);
  ASSERT_EQ(a.frame.cloud.size(), b.frame.cloud.size());
  for (std::size_t i = 0; i < a.frame.cloud.size(); i += 97)
    EXPECT_EQ(a.frame.cloud[i].getVector3fMap(), b.frame.cloud[i].getVector3fMap());
  // Placement: on the ground, in the camera's azimuth window, not overlapping each other or
  // the labelled real objects, no real non-ground point inside.
  BackgroundGroundPlane ground;
  ground.compute(real.cloud);
  BackgroundFreeSpace free_space(real.cloud, ground);
  std::vector<OrientedBox> boxes;
  for (const auto& l : real.labels)
    if (l.type != "DontCare") boxes.push_back(sensorBoxFromLabel(l, real.calib));
  for (const auto& ins : a.inserted) {
    const OrientedBox box = ins.object.labelBox();
    EXPECT_EQ(free_space.obstaclePointsInside(box, 0.3f), 0);
    EXPECT_NEAR(box.bottom_center.z(),
                ground.localHeight(box.bottom_center.x(), box.bottom_center.y()), 0.05f);
    EXPECT_LE(std::abs(std::atan2(box.bottom_center.y(), box.bottom_center.x())),
              params.max_abs_azimuth_deg * M_PI / 180.0 + 1e-3);
    for (const auto& other : boxes)
      EXPECT_FALSE(BackgroundFreeSpace::footprintsOverlap(box, other, 0.0f));
    boxes.push_back(box);
  }
  // The real car label is still there, untouched.
  ASSERT_GE(a.frame.labels.size(), real.labels.size());
  for (std::size_t i = 0; i < real.labels.size(); ++i)
    EXPECT_EQ(formatKittiLabelLine(a.frame.labels[i]), formatKittiLabelLine(real.labels[i]));
}

TEST(HybridDataset, WritesKittiFramesWithTheBackgroundsCalibrationAndResumes) {
  namespace fs = std::filesystem;
  const fs::path out = fs::path(VOTE3DEEP_BINARY_DIR) / "test_hybrid_dataset";
  fs::remove_all(out);
  const HybridDataset data(kSample, SimulationConfig(), defaultKittiCalibration());
  ASSERT_EQ(data.numBackgrounds(), 8u);
  DatasetRunOptions run;
  run.num_frames = 3;
  run.threads = 1;
  const DatasetProgress p = data.write(out.string(), run, 5);
  EXPECT_EQ(p.written, 3);
  FrameSource written(out.string());
  ASSERT_EQ(written.ids().size(), 3u);
  FrameSource real(kSample);
  for (int i = 0; i < 3; ++i) {
    const std::string id = written.ids()[i];
    const std::string bg = data.backgroundId(i);
    EXPECT_EQ(bg, real.ids()[i]);
    // The calibration is the background's, the real labels come first and unchanged.
    const KittiCalibration c = written.loadCalibration(id).value();
    const KittiCalibration r = real.loadCalibration(bg).value();
    EXPECT_TRUE(c.Tr_velo_to_cam.isApprox(r.Tr_velo_to_cam, 1e-9));
    const auto labels = written.loadLabels(id).value();
    const auto real_labels = real.loadLabels(bg).value();
    ASSERT_GE(labels.size(), real_labels.size());
    for (std::size_t k = 0; k < real_labels.size(); ++k)
      EXPECT_EQ(formatKittiLabelLine(labels[k]), formatKittiLabelLine(real_labels[k]));
    pcl::PointCloud<pcl::PointXYZI> cloud;
    written.loadCloud(id, cloud);
    EXPECT_GT(cloud.size(), 10000u);
  }
  EXPECT_TRUE(fs::is_regular_file(out / "ImageSets" / "train.txt"));
  // Resume: nothing left to do.
  const DatasetProgress again = data.write(out.string(), run, 5);
  EXPECT_EQ(again.written, 0);
  EXPECT_EQ(again.skipped, 3);
  fs::remove_all(out);
}

TEST(HybridDataset, UnlabelledPlainFolderGetsOnlyInsertedLabels) {
  namespace fs = std::filesystem;
  const fs::path in = fs::path(VOTE3DEEP_BINARY_DIR) / "test_hybrid_plain";
  fs::remove_all(in);
  fs::create_directories(in);
  const RealFrame real = loadReal("000004");
  savePointCloud((in / "street.pcd").string(), real.cloud);
  const HybridDataset data(in.string(), SimulationConfig(), defaultKittiCalibration());
  KittiCalibration calib;
  const HybridFrame f = data.produce(3, 0, &calib);
  EXPECT_TRUE(calib.Tr_velo_to_cam.isApprox(defaultKittiCalibration().Tr_velo_to_cam, 1e-9));
  EXPECT_TRUE(f.ground_found);
  EXPECT_GE(f.inserted.size(), 1u);
  std::size_t labelled = 0;
  for (const auto& ins : f.inserted) labelled += ins.label.has_value();
  EXPECT_EQ(f.frame.labels.size(), labelled);
  EXPECT_EQ(f.frame.cloud.size(), real.cloud.size() - f.removed_points + f.added_points);
  fs::remove_all(in);
}

TEST(HybridFrame, UnorderedCloudGivesTheSameInsertion) {
  // A PCD of unknown point order: rings come from elevation clustering instead of the scan
  // order.  The return rays are the same, so the inserted car must look the same.
  RealFrame real = loadReal("000001");
  BackgroundGroundPlane ground;
  ASSERT_TRUE(ground.compute(real.cloud));
  const SceneObject car = makeCar(15.0f, 3.0f, ground.localHeight(15.0f, 3.0f), 0.0f);
  HybridFrameGenerator gen;
  const HybridFrame ordered = gen.insert(real.cloud, {}, real.calib, {car}, 3, 0);
  SimRandom rng(17);
  for (std::size_t i = real.cloud.size() - 1; i > 0; --i)
    std::swap(real.cloud[i], real.cloud[rng.uniformInt(0, static_cast<int>(i))]);
  BackgroundRayPattern pattern;
  pattern.compute(real.cloud);
  EXPECT_FALSE(pattern.orderedScan());
  const HybridFrame shuffled = gen.insert(real.cloud, {}, real.calib, {car}, 3, 0);
  EXPECT_EQ(shuffled.removed_points, ordered.removed_points);
  EXPECT_NEAR(shuffled.inserted[0].returns, ordered.inserted[0].returns,
              0.1 * ordered.inserted[0].returns);
}

TEST(HybridFrame, SimulatedCarInPlaceOfARealCarGetsAsManyPoints) {
  // The most controlled realism check of an object: take a real, fully visible car, remove its
  // points, insert a simulated car of the label's size at the label's pose into the same scan
  // (same laser pattern, same occluders) and compare the point counts inside the box.  The cars
  // at 5-20 m are the 4 real cars of vote3deep_realism's car-points row (SimToRealStatistics):
  // their medians show whether that row's gap comes from the car meshes or from the poses.
  RealismStatistics stats;
  HybridFrameGenerator gen;
  double real_total = 0, sim_total = 0;
  int cars = 0;
  std::vector<double> real_near, sim_near;  // cars at 5-20 m
  // kitti_sample's camera-view crops (002155, 007347) cut cars the camera truncates; the
  // kitti_extra frames are full scans, which see such a car whole (000011 and 000016 hold the
  // two nearest real cars, 6.8 and 7.3 m away, seen obliquely).
  const std::vector<std::pair<std::string, std::string>> frames = {
      {kSample, "000002"}, {kSample, "000003"}, {kSample, "002155"}, {kSample, "007347"},
      {kExtra, "000011"},  {kExtra, "000013"},  {kExtra, "000016"}};
  for (const auto& [folder, id] : frames) {
    const RealFrame real = loadReal(id, folder);
    const bool full_scan = folder == kExtra;
    for (const auto& label : real.labels) {
      if (label.type != "Car" || label.occlusion != 0) continue;
      if (!full_scan && label.truncation > 0.3f) continue;
      const int real_points = stats.pointsInBox(real.cloud, label, real.calib);
      if (real_points < 20) continue;  // cropped away / too far to say anything
      const OrientedBox box = sensorBoxFromLabel(label, real.calib);
      pcl::PointCloud<pcl::PointXYZI> background;
      for (const auto& p : real.cloud)
        if (!box.contains(p.getVector3fMap(), 0.15f)) background.push_back(p);
      VehicleShape shape;
      shape.length = label.length;
      shape.width = label.width;
      shape.height = label.height;
      SceneObject car = ObjectFactory::makeVehicle(shape);
      const OrientedBox local = car.labelBox();  // pose zero: the mesh's own box
      car.yaw = box.yaw;
      const Eigen::Vector3f offset =
          Eigen::AngleAxisf(box.yaw, Eigen::Vector3f::UnitZ()) * local.bottom_center;
      car.position = box.bottom_center - offset;
      double sim_points = 0;
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const HybridFrame hf = gen.insert(background, {}, real.calib, {car}, seed, 0);
        sim_points += stats.pointsInBox(hf.frame.cloud, label, real.calib) / 3.0;
      }
      const float range = std::hypot(box.bottom_center.x(), box.bottom_center.y());
      std::printf(
          "[hybrid] %s car at %.1f m (%.2f x %.2f x %.2f): real %d points, simulated "
          "in its place %.1f\n",
          id.c_str(), range, label.length, label.width, label.height, real_points, sim_points);
      real_total += real_points;
      sim_total += sim_points;
      ++cars;
      if (range >= 5.0f && range <= 20.0f) {
        real_near.push_back(real_points);
        sim_near.push_back(sim_points);
      }
    }
  }
  ASSERT_GE(cars, 3);
  std::printf("[hybrid] %d real cars: simulated / real point count %.3f\n", cars,
              sim_total / real_total);
  EXPECT_NEAR(sim_total / real_total, 1.0, 0.25);
  ASSERT_EQ(real_near.size(), 4u);
  const double real_median = median(real_near), sim_median = median(sim_near);
  std::printf("[hybrid] the 4 cars at 5-20 m: median real %.0f, simulated in their place %.0f\n",
              real_median, sim_median);
  // At the real cars' own poses the simulated cars do not return fewer points.
  EXPECT_GE(sim_median, 0.9 * real_median);
}
