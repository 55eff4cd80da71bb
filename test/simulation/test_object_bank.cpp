// The object bank (object_bank.h) and its insertion into scans (object_bank_inserter.h), on a
// synthetic HDL-64E-like scan of flat ground with box obstacles: a bank object's points move
// with its box (range and elevation kept, mirrored with it), occlusion removes the inserted
// points behind the scan and the scan's returns behind the object, inserted boxes overlap
// neither each other nor labelled ones and lie in the camera's view, and generation is
// reproducible from the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/simulation/background_free_space.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/object_bank.h"
#include "pcl_vote3deep/simulation/object_bank_inserter.h"

using namespace pcl_vote3deep;

namespace {

constexpr float kGround = -1.73f;

struct Obstacle {
  Eigen::Vector3f lo, hi;  // axis-aligned, sensor frame
};

// Ray against an axis-aligned box (slabs); +inf for a miss.
float hitBox(const Eigen::Vector3f& d, const Obstacle& b) {
  float t0 = 0.0f, t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-9f) {
      if (0.0f < b.lo[a] || 0.0f > b.hi[a]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float ta = b.lo[a] / d[a], tb = b.hi[a] / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 && t0 > 0.0f ? t0 : std::numeric_limits<float>::infinity();
}

// 64 rings (+2 to -24.9 deg) x 1800 azimuths, first hit on the obstacles or the ground, 80 m.
pcl::PointCloud<pcl::PointXYZI> scanOf(const std::vector<Obstacle>& obstacles) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int ring = 0; ring < 64; ++ring) {
    const float e = (2.0f - 0.42f * ring) * static_cast<float>(kPi) / 180.0f;
    for (int k = 0; k < 1800; ++k) {
      const float a = (0.2f * k - 180.0f) * static_cast<float>(kPi) / 180.0f;
      const Eigen::Vector3f d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      float t = d.z() < 0.0f ? kGround / d.z() : std::numeric_limits<float>::infinity();
      for (const Obstacle& o : obstacles) t = std::min(t, hitBox(d, o));
      if (!(t < 80.0f)) continue;
      pcl::PointXYZI p;
      p.getVector3fMap() = t * d;
      p.intensity = 0.3f;
      cloud.push_back(p);
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  return cloud;
}

Obstacle carAt(float x, float y) {
  return {Eigen::Vector3f(x - 2.0f, y - 0.8f, kGround),
          Eigen::Vector3f(x + 2.0f, y + 0.8f, kGround + 1.5f)};
}

// The label of an axis-aligned obstacle as KITTI would write it (heading +x).
KittiObject labelOf(const Obstacle& o, const KittiCalibration& calib) {
  OrientedBox box;
  box.bottom_center =
      Eigen::Vector3f(0.5f * (o.lo.x() + o.hi.x()), 0.5f * (o.lo.y() + o.hi.y()), o.lo.z());
  box.length = o.hi.x() - o.lo.x();
  box.width = o.hi.y() - o.lo.y();
  box.height = o.hi.z() - o.lo.z();
  const KittiLabeler labeler(calib);
  return *labeler.boxToLabel(box, "Car");
}

// A bank of the one car of a scan with a car 15 m ahead, 3 m to the left.
ObjectBank carBank() {
  const KittiCalibration calib = defaultKittiCalibration();
  const Obstacle car = carAt(15.0f, 3.0f);
  ObjectBank bank;
  EXPECT_EQ(bank.addFrame(scanOf({car}), {labelOf(car, calib)}, calib, "src"), 1);
  return bank;
}

}  // namespace

TEST(ObjectBank, KeepsEachLabelledObjectWithItsPoints) {
  const ObjectBank bank = carBank();
  ASSERT_EQ(bank.size(), 1u);
  const BankObject& o = bank.objects()[0];
  EXPECT_EQ(o.type, "Car");
  EXPECT_EQ(o.source_id, "src");
  EXPECT_EQ(o.difficulty, 0);  // fully visible, tall, untruncated
  EXPECT_GT(o.points.size(), 100u);
  for (const auto& p : o.points) {
    EXPECT_TRUE(o.box.contains(p.getVector3fMap(), 0.06f));
    EXPECT_GT(p.z, o.box.bottom_center.z() + 0.1f);  // no ground
  }
}

TEST(ObjectBank, PointsMoveWithTheBox) {
  const ObjectBank bank = carBank();
  const BankObject& o = bank.objects()[0];
  for (bool mirror : {false, true})
    for (float angle : {-0.6f, 0.3f, 2.0f}) {
      const BankObject m = placedBankObject(o, angle, mirror, 0.2f);
      EXPECT_NEAR(m.box.bottom_center.head<2>().norm(), o.box.bottom_center.head<2>().norm(),
                  1e-4f);
      ASSERT_EQ(m.points.size(), o.points.size());
      for (std::size_t i = 0; i < o.points.size(); ++i) {
        const Eigen::Vector3f p = o.points[i].getVector3fMap(), q = m.points[i].getVector3fMap();
        EXPECT_TRUE(m.box.contains(q, 0.06f));
        EXPECT_NEAR(std::hypot(q.x(), q.y()), std::hypot(p.x(), p.y()), 1e-4f);  // same range
        EXPECT_NEAR(q.z(), p.z() + 0.2f, 1e-5f);
        // The point's place in its box: along the heading the same, across it mirrored.
        auto local = [](const OrientedBox& b, const Eigen::Vector3f& v) {
          const Eigen::Vector2f d = (v - b.bottom_center).head<2>();
          return Eigen::Vector2f(std::cos(b.yaw) * d.x() + std::sin(b.yaw) * d.y(),
                                 -std::sin(b.yaw) * d.x() + std::cos(b.yaw) * d.y());
        };
        const Eigen::Vector2f lp = local(o.box, p), lq = local(m.box, q);
        EXPECT_NEAR(lq.x(), lp.x(), 1e-4f);
        EXPECT_NEAR(lq.y(), mirror ? -lp.y() : lp.y(), 1e-4f);
      }
    }
}

TEST(ObjectBankInserter, OcclusionBothWays) {
  const ObjectBank bank = carBank();
  const KittiCalibration calib = defaultKittiCalibration();
  const BankObject& o = bank.objects()[0];
  const float range_az = std::atan2(o.box.bottom_center.y(), o.box.bottom_center.x());
  // A wall 8 m ahead covering azimuths -11..+11 deg, 1.2 m high: seen over it, the car's points
  // below about 0.7-0.85 m are hidden.
  const Obstacle wall{Eigen::Vector3f(8.0f, -1.6f, kGround),
                      Eigen::Vector3f(8.3f, 1.6f, kGround + 1.2f)};
  const pcl::PointCloud<pcl::PointXYZI> scan = scanOf({wall});
  const ObjectBankInserter inserter(bank);
  // The car turned to azimuth 0 (behind the wall), and a mirrored copy (at -range_az before the
  // turn) turned to +25 deg, in the open.
  const BankObject behind = placedBankObject(o, -range_az, false, 0.0f);
  const BankObject open = placedBankObject(o, 0.436f + range_az, true, 0.0f);
  const BankInsertion r = inserter.insert(scan, {}, calib, {behind, open});
  ASSERT_EQ(r.inserted.size(), 2u);
  // Behind the wall: its lower points are gone, its upper ones stay.
  EXPECT_LT(r.inserted[0].points.size(), behind.points.size());
  EXPECT_GT(r.inserted[0].points.size(), 0u);
  for (const auto& p : r.inserted[0].points) EXPECT_GT(p.z, kGround + 0.6f);
  // In the open: nothing hidden (the mirrored copy keeps all its points).
  EXPECT_EQ(r.inserted[1].points.size(), open.points.size());
  EXPECT_EQ(r.removed_object_points, behind.points.size() - r.inserted[0].points.size());
  // The ground behind the open car is gone; the ground in front of it stays.
  EXPECT_GT(r.removed_scan_points, 100u);
  const float open_range = open.box.bottom_center.head<2>().norm();
  int ground_in_front = 0;
  for (std::size_t i = 0; i < r.cloud.size(); ++i) {
    if (r.point_source[i] != -1) continue;
    const Eigen::Vector3f p = r.cloud[i].getVector3fMap();
    const float az = std::atan2(p.y(), p.x());
    if (std::abs(wrapAngle(az - 0.436f)) < 0.02f && std::abs(p.z() - kGround) < 0.05f) {
      EXPECT_LT(p.head<2>().norm(), open_range + 0.5f) << "ground behind the inserted car";
      ++ground_in_front;
    }
  }
  EXPECT_GT(ground_in_front, 10);
  // Every point is the scan's or an inserted one, counted once.
  EXPECT_EQ(r.cloud.size(), scan.size() - r.removed_scan_points + r.inserted[0].points.size() +
                                r.inserted[1].points.size());
  // Labels: both in view, the real label's class and size.
  ASSERT_EQ(r.labels.size(), 2u);
  for (const KittiObject& l : r.labels) {
    EXPECT_EQ(l.type, "Car");
    EXPECT_NEAR(l.length, o.label.length, 1e-5f);
  }
  EXPECT_GE(r.labels[0].occlusion, 1);  // about half hidden
  EXPECT_EQ(r.labels[1].occlusion, 0);
}

TEST(ObjectBankInserter, FreeSpaceNoOverlapsCameraViewAndSeed) {
  const ObjectBank bank = carBank();
  const KittiCalibration calib = defaultKittiCalibration();
  const Obstacle parked = carAt(12.0f, -4.0f);
  const KittiObject parked_label = labelOf(parked, calib);
  const pcl::PointCloud<pcl::PointXYZI> scan = scanOf({parked});
  BankInsertionParameters params;
  params.min_objects = params.max_objects = 4;
  const ObjectBankInserter inserter(bank, params);
  const BankInsertion a = inserter.generate(scan, {parked_label}, calib, 5, 0);
  ASSERT_TRUE(a.ground_found);
  ASSERT_GE(a.inserted.size(), 2u);
  const OrientedBox parked_box = sensorBoxFromLabel(parked_label, calib);
  for (std::size_t i = 0; i < a.inserted.size(); ++i) {
    const OrientedBox& b = a.inserted[i].box;
    EXPECT_FALSE(BackgroundFreeSpace::footprintsOverlap(b, parked_box, 0.0f));
    for (std::size_t j = i + 1; j < a.inserted.size(); ++j)
      EXPECT_FALSE(BackgroundFreeSpace::footprintsOverlap(b, a.inserted[j].box, 0.0f));
    const float az = std::atan2(b.bottom_center.y(), b.bottom_center.x());
    EXPECT_LE(std::abs(az), 40.0f * static_cast<float>(kPi) / 180.0f + 1e-4f);
    // Same range as the bank object, standing on the ground.
    EXPECT_NEAR(b.bottom_center.head<2>().norm(),
                bank.objects()[0].box.bottom_center.head<2>().norm(), 1e-3f);
    EXPECT_NEAR(b.bottom_center.z(), kGround, 0.1f);
  }
  // The real label first, then one per inserted object.
  ASSERT_EQ(a.labels.size(), 1 + a.inserted.size());
  EXPECT_EQ(a.labels[0].location, parked_label.location);
  // Same seed and frame, same result; another seed, another one.
  const BankInsertion again = inserter.generate(scan, {parked_label}, calib, 5, 0);
  ASSERT_EQ(again.cloud.size(), a.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); i += 101) EXPECT_EQ(again.cloud[i].x, a.cloud[i].x);
  for (std::size_t i = 0; i < a.labels.size(); ++i)
    EXPECT_EQ(formatKittiLabelLine(again.labels[i]), formatKittiLabelLine(a.labels[i]));
  const BankInsertion other = inserter.generate(scan, {parked_label}, calib, 6, 0);
  bool differs = other.inserted.size() != a.inserted.size();
  for (std::size_t i = 0; !differs && i < a.inserted.size(); ++i)
    differs = other.inserted[i].box.yaw != a.inserted[i].box.yaw;
  EXPECT_TRUE(differs);
}
