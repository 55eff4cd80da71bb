// Sensor model and Embree ray casting: the HDL-64E layout, the return model's monotonicity,
// and Embree's hits compared with a brute-force Moller-Trumbore reference on random meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcl_vote3deep/simulation/hdl64e_sensor.h"
#include "pcl_vote3deep/simulation/ray_caster.h"
#include "pcl_vote3deep/simulation/sim_random.h"

using namespace pcl_vote3deep;

namespace {
constexpr float kDeg = 3.14159265358979f / 180.0f;

// Reference: nearest hit of a ray with every triangle (Moller-Trumbore), -1 if none.
float bruteForce(const TriangleMesh& m, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                 float t_max, int* tri) {
  float best = std::numeric_limits<float>::infinity();
  *tri = -1;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const Eigen::Vector3f a = m.vertices[m.triangles[i][0]], b = m.vertices[m.triangles[i][1]],
                          c = m.vertices[m.triangles[i][2]];
    const Eigen::Vector3f e1 = b - a, e2 = c - a, p = d.cross(e2);
    const float det = e1.dot(p);
    if (std::abs(det) < 1e-12f) continue;
    const Eigen::Vector3f s = o - a;
    const float u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3f q = s.cross(e1);
    const float v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const float t = e2.dot(q) / det;
    if (t > 0 && t < t_max && t < best) {
      best = t;
      *tri = static_cast<int>(i);
    }
  }
  return *tri >= 0 ? best : -1.0f;
}
}  // namespace

TEST(Hdl64eSensor, KittiLayout) {
  SensorParameters p;
  p.elevation_offset_sigma_deg = 0.0f;
  p.azimuth_offset_sigma_deg = 0.0f;
  const Hdl64eSensor s(p);
  EXPECT_EQ(Hdl64eSensor::kNumLasers, 64);
  EXPECT_NEAR(s.laserElevation(0), 2.0f * kDeg, 1e-5);
  EXPECT_NEAR(s.laserElevation(31), -8.33f * kDeg, 1e-5);
  EXPECT_NEAR(s.laserElevation(32), -8.83f * kDeg, 1e-5);
  EXPECT_NEAR(s.laserElevation(63), -24.9f * kDeg, 1e-5);
  for (int i = 1; i < 64; ++i) EXPECT_LT(s.laserElevation(i), s.laserElevation(i - 1));
  // Upper block ~1/3 deg, lower block ~1/2 deg spacing.
  EXPECT_NEAR((s.laserElevation(0) - s.laserElevation(1)) / kDeg, 1.0 / 3.0, 0.01);
  EXPECT_NEAR((s.laserElevation(40) - s.laserElevation(41)) / kDeg, 0.52, 0.02);
  EXPECT_EQ(s.numRays(), 64 * p.azimuth_steps);
  const Eigen::Vector3f d = s.rayDirection(10, p.azimuth_steps / 4);
  EXPECT_NEAR(d.norm(), 1.0f, 1e-5);
  EXPECT_GT(d.y(), 0.99f * std::cos(s.laserElevation(10)));  // a quarter turn: +y (left)
  EXPECT_EQ(s.nearestLaser(s.laserElevation(17)), 17);
}

TEST(Hdl64eSensor, CalibrationOffsetsAreSeededAndSmall) {
  SensorParameters p;
  const Hdl64eSensor a(p), b(p);
  p.calibration_seed += 1;
  const Hdl64eSensor c(p);
  bool differ = false;
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ(a.laserElevation(i), b.laserElevation(i));
    EXPECT_LT(std::abs(a.laserElevation(i) - a.nominalElevation(i)), 0.2f * kDeg);
    differ |= a.laserElevation(i) != c.laserElevation(i);
  }
  EXPECT_TRUE(differ);
}

TEST(Hdl64eSensor, ReturnModel) {
  const Hdl64eSensor s;
  const Material& car = materialProperties(MaterialId::CarPaint);
  const Material& glass = materialProperties(MaterialId::Glass);
  const Material& plate = materialProperties(MaterialId::Plate);
  const Material& asphalt = materialProperties(MaterialId::Asphalt);
  // Dropouts grow with range, grazing incidence and low albedo; glass returns little.
  EXPECT_GT(s.detectionProbability(car, 0.4f, 1.0f, 10.0f), 0.9f);
  EXPECT_GT(s.detectionProbability(car, 0.4f, 1.0f, 20.0f),
            s.detectionProbability(car, 0.4f, 1.0f, 80.0f));
  EXPECT_GT(s.detectionProbability(car, 0.4f, 0.9f, 30.0f),
            s.detectionProbability(car, 0.4f, 0.1f, 30.0f));
  EXPECT_GT(s.detectionProbability(car, 0.6f, 1.0f, 60.0f),
            s.detectionProbability(car, 0.1f, 1.0f, 60.0f));
  // Glass (revision 4): a weak echo near the sensor, next to none far away, below paint at both.
  EXPECT_LT(s.detectionProbability(glass, glass.albedo, 1.0f, 10.0f),
            s.detectionProbability(car, 0.4f, 1.0f, 10.0f));
  EXPECT_GT(s.detectionProbability(glass, glass.albedo, 1.0f, 10.0f), 0.4f);
  EXPECT_LT(s.detectionProbability(glass, glass.albedo, 1.0f, 40.0f), 0.05f);
  EXPECT_EQ(s.detectionProbability(car, 0.4f, 1.0f, 130.0f), 0.0f);  // beyond 120 m
  EXPECT_EQ(s.detectionProbability(car, 0.4f, 0.01f, 10.0f), 0.0f);  // beyond grazing cutoff
  // Reflectance in 0..1: plates bright, road darker, falling with range.
  EXPECT_GT(s.expectedReflectance(plate, plate.albedo, 0.7f, 15.0f), 0.85f);
  const float road = s.expectedReflectance(asphalt, asphalt.albedo, 0.1f, 10.0f);
  EXPECT_GT(road, 0.1f);
  EXPECT_LT(road, 0.45f);
  EXPECT_LT(s.expectedReflectance(asphalt, asphalt.albedo, 0.1f, 60.0f), 0.5f * road);
  SimRandom rng(3);
  double mean_err = 0;
  int n = 0;
  for (int i = 0; i < 2000; ++i) {
    const SensorReturn r = s.sampleReturn(car, 0.4f, 1.0f, 10.0f, rng);
    if (!r.valid) continue;
    EXPECT_GE(r.reflectance, 0.0f);
    EXPECT_LE(r.reflectance, 1.0f);
    mean_err += (r.range - 10.0) * (r.range - 10.0);
    ++n;
  }
  ASSERT_GT(n, 1800);
  EXPECT_NEAR(std::sqrt(mean_err / n), s.parameters().range_noise_sigma, 0.005);  // 3 cm
}

TEST(RayCaster, BoxHitDistanceNormalAndId) {
  TriangleMesh box;
  box.addBox(Eigen::Vector3f(10, -1, -1), Eigen::Vector3f(12, 1, 1), MaterialId::Wall);
  RayCaster rc;
  rc.addMesh(box, 7);
  rc.commit();
  const RayHit h = rc.intersect(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), 100.0f);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 10.0f, 1e-4);
  EXPECT_EQ(h.object, 7);
  EXPECT_EQ(h.material, MaterialId::Wall);
  EXPECT_NEAR(h.normal.x(), -1.0f, 1e-5);
  EXPECT_FALSE(rc.intersect(Eigen::Vector3f::Zero(), -Eigen::Vector3f::UnitX(), 100.0f).hit());
  EXPECT_FALSE(rc.intersect(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), 9.0f).hit());
  EXPECT_TRUE(rc.occluded(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), 11.0f));
  EXPECT_FALSE(rc.occluded(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), 9.0f));
}

TEST(RayCaster, PacketsMatchBruteForceOnRandomMeshes) {
  SimRandom rng(42);
  for (int trial = 0; trial < 3; ++trial) {
    TriangleMesh m;
    for (int i = 0; i < 40; ++i) {
      const Eigen::Vector3f c(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-3, 3));
      const Eigen::Vector3f h(rng.uniform(0.2, 2), rng.uniform(0.2, 2), rng.uniform(0.2, 2));
      if (i % 2)
        m.addBox(c - h, c + h, MaterialId::Building);
      else
        m.addEllipsoid(h, 5, 7, MaterialId::Foliage, Eigen::Affine3f(Eigen::Translation3f(c)), &rng,
                       0.2f);
    }
    RayCaster rc;
    rc.addMesh(m, 0);
    rc.commit();
    const int n = 700;  // not a multiple of 16: tests the partial packet
    std::vector<float> dirs(3 * n);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3f d(rng.normal(), rng.normal(), 0.3 * rng.normal());
      d.normalize();
      dirs[3 * i] = d.x();
      dirs[3 * i + 1] = d.y();
      dirs[3 * i + 2] = d.z();
    }
    const Eigen::Vector3f o(0.1f, -0.2f, 0.05f);
    std::vector<RayHit> hits(n);
    rc.intersect(o, dirs.data(), n, 60.0f, hits.data());
    int agree = 0, hit_count = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3f d(dirs[3 * i], dirs[3 * i + 1], dirs[3 * i + 2]);
      int tri;
      const float t = bruteForce(m, o, d, 60.0f, &tri);
      const RayHit single = rc.intersect(o, d, 60.0f);
      EXPECT_EQ(single.hit(), hits[i].hit());
      if (t < 0) {
        agree += !hits[i].hit();
        continue;
      }
      ++hit_count;
      if (hits[i].hit() && std::abs(hits[i].t - t) < 1e-3f * std::max(1.0f, t)) ++agree;
    }
    EXPECT_GT(hit_count, 50);
    EXPECT_GE(agree, n - 2);  // edge-on grazes may differ by one ulp
  }
}
