// KITTI label conventions of simulated objects: known objects in known poses give the expected
// label lines (2D box, truncation, occlusion, alpha, rotation_y), computed here independently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/lidar_simulator.h"
#include "pcl_vote3deep/simulation/object_factory.h"

using namespace pcl_vote3deep;

namespace {

SceneObject car(float x, float y, float yaw, float l = 4.0f, float w = 1.7f, float h = 1.5f) {
  VehicleShape s;
  s.length = l;
  s.width = w;
  s.height = h;
  SceneObject o = ObjectFactory::makeVehicle(s);
  o.position = Eigen::Vector3f(x, y, -1.73f);
  o.yaw = yaw;
  return o;
}

Scene sceneWith(std::vector<SceneObject> objects) {
  Scene s;
  SceneObject ground;
  ground.mesh.addQuad(Eigen::Vector3f(-100, -100, -1.73f), Eigen::Vector3f(100, -100, -1.73f),
                      Eigen::Vector3f(100, 100, -1.73f), Eigen::Vector3f(-100, 100, -1.73f),
                      MaterialId::Asphalt);
  s.objects.push_back(ground);
  for (auto& o : objects) s.objects.push_back(std::move(o));
  return s;
}

struct Labelled {
  std::vector<KittiObject> labels;
  SimulatedScan scan;
};

Labelled run(const Scene& scene) {
  RayCaster rc;
  rc.build(scene);
  Labelled out;
  LidarSimulator(Hdl64eSensor()).scan(rc, scene, 1, out.scan);
  out.labels = KittiLabeler(defaultKittiCalibration()).label(scene, rc, out.scan, 1);
  return out;
}

// Independent reference (the KITTI devkit's computeBox3D): corners of the label's box in the
// rect frame from location / dimensions / rotation_y, projected with P2, min/max.
Eigen::Vector4d referenceBox(const KittiCalibration& k, const KittiObject& o) {
  const double c = std::cos(o.rotation_y), s = std::sin(o.rotation_y);
  const double l = o.length, w = o.width, h = o.height;
  const double xs[8] = {l / 2, l / 2, -l / 2, -l / 2, l / 2, l / 2, -l / 2, -l / 2};
  const double ys[8] = {0, 0, 0, 0, -h, -h, -h, -h};
  const double zs[8] = {w / 2, -w / 2, -w / 2, w / 2, w / 2, -w / 2, -w / 2, w / 2};
  Eigen::Vector4d r(1e9, 1e9, -1e9, -1e9);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p(c * xs[i] + s * zs[i] + o.location.x(), ys[i] + o.location.y(),
                            -s * xs[i] + c * zs[i] + o.location.z());
    const Eigen::Vector3d q = k.P[2] * p.homogeneous();
    r[0] = std::min(r[0], q.x() / q.z());
    r[1] = std::min(r[1], q.y() / q.z());
    r[2] = std::max(r[2], q.x() / q.z());
    r[3] = std::max(r[3], q.y() / q.z());
  }
  return r;
}
}  // namespace

TEST(KittiLabeler, CarStraightAheadAt10m) {
  const Scene scene = sceneWith({car(10.0f, 0.0f, 0.0f)});
  const Labelled r = run(scene);
  ASSERT_EQ(r.labels.size(), 1u);
  const KittiObject& l = r.labels[0];
  const KittiCalibration k = defaultKittiCalibration();
  const OrientedBox box = scene.objects[1].labelBox();
  EXPECT_EQ(l.type, "Car");
  EXPECT_FLOAT_EQ(l.truncation, 0.0f);
  EXPECT_EQ(l.occlusion, 0);
  // Tight box of the mesh: the requested shape (plates/lights add 1 cm at each end).
  EXPECT_NEAR(l.length, 4.0f, 0.02f);
  EXPECT_NEAR(l.width, 1.7f, 0.01f);
  EXPECT_NEAR(l.height, 1.5f, 0.02f);  // wheels are 14-gons: the lowest vertex is ~1 cm up
  // Heading along velodyne +x = camera +z: rotation_y = -pi/2; alpha = ry - atan2(x, z).
  EXPECT_NEAR(l.rotation_y, -kPi / 2, 0.01);
  EXPECT_NEAR(l.alpha, l.rotation_y - std::atan2(l.location.x(), l.location.z()), 1e-4);
  // Location: bottom centre in the rect frame, ~1.65 m below the camera, ~10 m ahead.
  const Eigen::Vector3d loc = k.velodyneToRect(box.bottom_center.cast<double>());
  EXPECT_NEAR(l.location.x(), loc.x(), 1e-4);
  EXPECT_NEAR(l.location.y(), loc.y(), 1e-4);
  EXPECT_NEAR(l.location.z(), loc.z(), 1e-4);
  EXPECT_NEAR(l.location.z(), 10.0 - 0.27, 0.1);
  EXPECT_NEAR(l.location.y(), 1.73 - 0.08, 0.1);
  // 2D box: the projected 3D box.
  const Eigen::Vector4d ref = referenceBox(k, l);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(l.bbox[i], ref[i], 0.05) << i;
  // ...and the io module's projection agrees.
  const auto io_box = k.projectBoxToImage(l);
  ASSERT_TRUE(io_box.has_value());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(l.bbox[i], (*io_box)[i], 0.05) << i;
  EXPECT_GT(r.scan.object_points[1], 300);
  // The formatted line round-trips.
  const KittiObject back = parseKittiLabelLine(formatKittiLabelLine(l));
  EXPECT_EQ(back.type, "Car");
  EXPECT_NEAR(back.bbox[0], l.bbox[0], 0.006);
}

TEST(KittiLabeler, CarLeftPartlyOutsideImageIsTruncated) {
  const Scene scene = sceneWith({car(5.0f, 4.5f, 0.0f)});
  const Labelled r = run(scene);
  ASSERT_EQ(r.labels.size(), 1u);
  const KittiObject& l = r.labels[0];
  EXPECT_EQ(l.type, "Car");
  EXPECT_FLOAT_EQ(l.bbox[0], 0.0f);  // clipped at the left edge
  const Eigen::Vector4d ref = referenceBox(defaultKittiCalibration(), l);
  ASSERT_LT(ref[0], 0.0);
  const double full = (ref[2] - ref[0]) * (ref[3] - ref[1]);
  const double inside =
      (std::min(ref[2], 1241.0) - 0.0) * (std::min(ref[3], 374.0) - std::max(ref[1], 0.0));
  EXPECT_NEAR(l.truncation, 1.0 - inside / full, 0.01);
  EXPECT_GT(l.truncation, 0.1f);
  // rotation_y about camera y; alpha differs from it by the viewing angle.
  EXPECT_NEAR(l.rotation_y, -kPi / 2, 0.01);
  EXPECT_GT(std::abs(l.alpha - l.rotation_y), 0.3);
}

TEST(KittiLabeler, CarBehindAnotherIsOccluded) {
  const Scene scene = sceneWith({car(10.0f, 0.0f, 0.0f), car(17.0f, 1.2f, 0.0f)});
  const Labelled r = run(scene);
  ASSERT_EQ(r.labels.size(), 2u);
  const KittiObject* front = &r.labels[0];
  const KittiObject* back = &r.labels[1];
  if (front->location.z() > back->location.z()) std::swap(front, back);
  EXPECT_EQ(front->occlusion, 0);
  EXPECT_GE(back->occlusion, 1);
  EXPECT_LT(r.scan.object_points[2], r.scan.object_points[1] / 3);
}

TEST(KittiLabeler, ObjectBehindCameraIsNotLabelled) {
  const Labelled r = run(sceneWith({car(-10.0f, 0.0f, 0.0f)}));
  EXPECT_TRUE(r.labels.empty());
  EXPECT_GT(r.scan.object_points[1], 100);  // the sensor sees it all the same
}

TEST(KittiLabeler, FarCarIsLabelledAsKittisAnnotatorsDo) {
  // At 70 m a car's 2D box is under the benchmark's 25 px, and KITTI's annotators still label
  // it a car (a third of the real cars in data/): so does the simulator.
  const Labelled far = run(sceneWith({car(70.0f, 0.0f, 0.3f)}));
  ASSERT_EQ(far.labels.size(), 1u);
  EXPECT_EQ(far.labels[0].type, "Car");
  EXPECT_LT(far.labels[0].bboxHeight(), 25.0f);
  EXPECT_GE(far.labels[0].bboxHeight(), LabelingParameters().min_bbox_height);
  EXPECT_NEAR(far.labels[0].location.z(), 70.0f, 1.0f);
  // Beyond max_label_depth (80 m) only a DontCare region is written.
  const Labelled beyond = run(sceneWith({car(90.0f, 0.0f, 0.3f)}));
  ASSERT_EQ(beyond.labels.size(), 1u);
  EXPECT_TRUE(beyond.labels[0].isDontCare());
  EXPECT_EQ(beyond.labels[0].location.x(), -1000.0f);
  // The old rule (25 px, 5 returns) made the 70 m car DontCare.
  LabelingParameters old;
  old.min_bbox_height = 25.0f;
  old.min_points = 5;
  const SceneObject o = car(70.0f, 0.0f, 0.3f);
  const auto l = KittiLabeler(defaultKittiCalibration(), old).labelObject(o, 1.0f, 20);
  ASSERT_TRUE(l.has_value());
  EXPECT_TRUE(l->isDontCare());
  const auto two = KittiLabeler(defaultKittiCalibration()).labelObject(o, 1.0f, 2);
  ASSERT_TRUE(two.has_value());
  EXPECT_EQ(two->type, "Car");  // two returns are enough, as in KITTI's far labels
}

TEST(KittiLabeler, AnglesAndClasses) {
  const KittiLabeler lab(defaultKittiCalibration());
  // Heading to the left (velodyne +y = camera -x): rotation_y = pi (or -pi).
  const KittiCalibration& calib = lab.calibration();
  EXPECT_NEAR(std::abs(rotationYFromSensorYaw(static_cast<float>(kPi / 2), calib)), kPi, 0.01);
  EXPECT_NEAR(rotationYFromSensorYaw(static_cast<float>(-kPi / 2), calib), 0.0, 0.01);
  EXPECT_NEAR(observationAngle(0.0f, Eigen::Vector3f(10, 0, 10)), -kPi / 4, 1e-5);
  EXPECT_NEAR(std::abs(wrapAngle(static_cast<float>(3 * kPi))), kPi, 1e-4);
  EXPECT_EQ(lab.occlusionLevel(0.9f), 0);
  EXPECT_EQ(lab.occlusionLevel(0.5f), 1);
  EXPECT_EQ(lab.occlusionLevel(0.1f), 2);
  EXPECT_STREQ(kittiTypeName(ObjectClass::PersonSitting), "Person_sitting");
  EXPECT_STREQ(kittiTypeName(ObjectClass::Van), "Van");
  EXPECT_EQ(*objectClassFromName("Truck"), ObjectClass::Truck);
  EXPECT_FALSE(objectClassFromName("Tree").has_value());
}

TEST(ObjectFactory, ShapesInKittiRanges) {
  SimRandom rng(5);
  for (int i = 0; i < 40; ++i) {
    const OrientedBox c = ObjectFactory::makeRandom(ObjectClass::Car, rng).labelBox();
    EXPECT_GE(c.length, 3.2f);
    EXPECT_LE(c.length, 5.55f);
    EXPECT_GE(c.width, 1.4f);
    EXPECT_LE(c.width, 2.0f);
    EXPECT_GE(c.height, 1.28f);
    EXPECT_LE(c.height, 1.9f);
    const OrientedBox p = ObjectFactory::makeRandom(ObjectClass::Pedestrian, rng).labelBox();
    EXPECT_GE(p.height, 1.38f);
    EXPECT_LE(p.height, 2.02f);
    EXPECT_LT(p.length, 1.3f);
    const OrientedBox b = ObjectFactory::makeRandom(ObjectClass::Cyclist, rng).labelBox();
    EXPECT_GE(b.length, 1.6f);
    EXPECT_LE(b.length, 1.95f);
    EXPECT_GT(b.height, 1.2f);
    const OrientedBox s = ObjectFactory::makeRandom(ObjectClass::PersonSitting, rng).labelBox();
    EXPECT_LT(s.height, 1.6f);
  }
  // A car's glass returns few points: the cabin glass share of returns is small.
  const Scene scene = sceneWith({car(8.0f, 0.0f, 0.6f)});
  RayCaster rc;
  rc.build(scene);
  std::vector<float> dirs;
  const Hdl64eSensor sensor;
  sensor.rayDirections(dirs);
  std::vector<RayHit> hits(dirs.size() / 3);
  rc.intersect(Eigen::Vector3f::Zero(), dirs.data(), hits.size(), 120.0f, hits.data());
  int glass_hits = 0;
  for (const auto& h : hits) glass_hits += h.hit() && h.material == MaterialId::Glass;
  SimulatedScan scan;
  LidarSimulator(sensor).scan(rc, scene, 3, scan);
  int car_points = scan.object_points[1];
  EXPECT_GT(glass_hits, 100);
  EXPECT_GT(car_points, 200);
}

namespace {
/// Triangles of material m whose centroid lies at object-frame height in [z0, z1].
int trianglesAt(const TriangleMesh& mesh, MaterialId m, float z0, float z1) {
  int n = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.materials[t] != m) continue;
    float z = 0;
    for (int k = 0; k < 3; ++k) z += mesh.vertices[mesh.triangles[t][k]].z() / 3.0f;
    n += z >= z0 && z <= z1;
  }
  return n;
}
}  // namespace

// The street furniture that drew the pedestrian model's false alarms on real frames: posts with
// signal heads, push buttons and several signs, cabinets and warning boards, in their sizes.
TEST(ObjectFactory, PedestrianSizedStreetFurniture) {
  SimRandom rng(11);
  int buttons = 0, multi_plate = 0;
  for (int i = 0; i < 60; ++i) {
    const SceneObject tl = ObjectFactory::makeTrafficLight(rng);
    EXPECT_EQ(tl.object_class, ObjectClass::Background);
    const OrientedBox b = tl.labelBox();
    EXPECT_GE(b.height, 3.0f);
    EXPECT_LE(b.height, 4.65f);
    EXPECT_LE(std::max(b.length, b.width), 0.9f);
    // Signal head: metal at the top, wider than the pole.
    EXPECT_GE(trianglesAt(tl.mesh, MaterialId::PoleMetal, b.height - 1.2f, b.height + 0.01f), 12);
    buttons += trianglesAt(tl.mesh, MaterialId::PoleMetal, 1.0f, 1.3f) > 0 &&
               trianglesAt(tl.mesh, MaterialId::PoleMetal, 1.0f, 1.3f) !=
                   trianglesAt(tl.mesh, MaterialId::PoleMetal, 1.31f, 1.6f);
    const OrientedBox c = ObjectFactory::makeCabinet(rng).labelBox();
    EXPECT_GE(c.height, 0.9f);
    EXPECT_LE(c.height, 1.6f);
    EXPECT_GE(c.width, 0.4f);
    EXPECT_LE(c.width, 0.9f);
    const SceneObject d = ObjectFactory::makeDelineator(rng);
    EXPECT_GE(d.labelBox().height, 0.9f);
    EXPECT_LE(d.labelBox().height, 1.3f);
    EXPECT_GT(trianglesAt(d.mesh, MaterialId::SignFace, 0.1f, 1.3f), 0);
    // Plates = disjoint height intervals of the sign sheeting (stacked 5 cm apart).
    const SceneObject s = ObjectFactory::makeSign(rng);
    std::vector<std::pair<float, float>> spans;
    for (std::size_t t = 0; t < s.mesh.triangles.size(); ++t) {
      if (s.mesh.materials[t] != MaterialId::SignFace) continue;
      float lo = 1e9f, hi = -1e9f;
      for (int k = 0; k < 3; ++k) {
        lo = std::min(lo, s.mesh.vertices[s.mesh.triangles[t][k]].z());
        hi = std::max(hi, s.mesh.vertices[s.mesh.triangles[t][k]].z());
      }
      spans.emplace_back(lo, hi);
    }
    std::sort(spans.begin(), spans.end());
    int plates = 0;
    float end = -1e9f;
    for (const auto& [lo, hi] : spans) {
      if (lo > end + 0.01f) ++plates;
      end = std::max(end, hi);
    }
    EXPECT_GE(plates, 1);
    EXPECT_LE(plates, 3);
    multi_plate += plates > 1;
  }
  EXPECT_GT(buttons, 25);  // 70 % of the posts
  EXPECT_GT(multi_plate, 8);
  EXPECT_LT(multi_plate, 40);
}

TEST(LidarSimulator, TiltedSensorReportsPointsInItsOwnFrame) {
  Scene scene = sceneWith({car(10.0f, 0.0f, 0.0f)});
  scene.sensor_pitch = 2.0f * static_cast<float>(kPi) / 180.0f;
  scene.sensor_roll = -1.0f * static_cast<float>(kPi) / 180.0f;
  RayCaster rc;
  rc.build(scene);
  SimulatedScan scan;
  LidarSimulator(Hdl64eSensor()).scan(rc, scene, 1, scan);
  const Eigen::Matrix3f R = scene.sensorToWorld();
  int ground = 0, tilted = 0;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    if (scan.point_object[i] != 0) continue;
    const Eigen::Vector3f p = scan.cloud[i].getVector3fMap();
    EXPECT_NEAR((R * p).z(), -1.73f, 0.1f);  // level in the world frame
    ++ground;
    if (p.head<2>().norm() > 15.0f && std::abs(p.z() + 1.73f) > 0.2f) ++tilted;
  }
  EXPECT_GT(ground, 20000);
  EXPECT_GT(tilted, 100);  // ...and visibly tilted in the sensor frame
  // The label box is expressed in the sensor frame too.
  const auto labels = KittiLabeler(defaultKittiCalibration()).label(scene, rc, scan, 1);
  ASSERT_EQ(labels.size(), 1u);
  const OrientedBox box = scene.toSensorFrame(scene.objects[1].labelBox());
  const Eigen::Vector3d loc =
      defaultKittiCalibration().velodyneToRect(box.bottom_center.cast<double>());
  EXPECT_NEAR(labels[0].location.y(), loc.y(), 1e-4);
  EXPECT_GT(std::abs(labels[0].location.y() - 1.65f), 0.2f);  // 10 m x tan(2 deg) = 0.35 m
}
