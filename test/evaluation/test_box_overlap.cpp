// Box overlaps: image IoU by hand, rotated BEV/3D IoU against a brute-force dense-sampling
// reference on random box pairs, and the footprint convention against KittiCalibration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "pcl_vote3deep/evaluation/box_overlap.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"

using namespace pcl_vote3deep;

namespace {

// Brute-force reference: jittered sampling (one uniform point per cell) of the union of the
// two footprints' bounding rectangles, N x N cells, and of the vertical extents, M cells.
struct SampledOverlap {
  double area_a = 0, area_b = 0, area_both = 0;
  double h_a = 0, h_b = 0, h_both = 0;
};

// A footprint test with the box's sine and cosine computed once.
struct Footprint {
  explicit Footprint(const CameraBox3D& b)
      : x(b.x),
        z(b.z),
        c(std::cos(b.rotation_y)),
        s(std::sin(b.rotation_y)),
        hl(b.length / 2),
        hw(b.width / 2) {}
  bool inside(double px, double pz) const {
    const double dx = px - x, dz = pz - z;
    // Inverse of x = c*u + s*v, z = -s*u + c*v.
    const double u = c * dx - s * dz, v = s * dx + c * dz;
    return std::abs(u) <= hl && std::abs(v) <= hw;
  }
  double x, z, c, s, hl, hw;
};

// Cheap uniform numbers in [0, 1) for millions of samples (xorshift64*).
struct FastUniform {
  explicit FastUniform(std::uint64_t seed) : state(seed | 1) {}
  double operator()() {
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return static_cast<double>((state * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
  }
  std::uint64_t state;
};

SampledOverlap sampleOverlap(const CameraBox3D& a, const CameraBox3D& b, int n, int m,
                             std::mt19937& rng) {
  double x0 = 1e9, x1 = -1e9, z0 = 1e9, z1 = -1e9;
  for (const auto* box : {&a, &b}) {
    const double r = 0.5 * std::hypot(box->length, box->width);
    x0 = std::min(x0, box->x - r);
    x1 = std::max(x1, box->x + r);
    z0 = std::min(z0, box->z - r);
    z1 = std::max(z1, box->z + r);
  }
  FastUniform u01(rng());
  const Footprint fa(a), fb(b);
  const double hx = (x1 - x0) / n, hz = (z1 - z0) / n;
  long na = 0, nb = 0, nab = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double px = x0 + (i + u01()) * hx, pz = z0 + (k + u01()) * hz;
      const bool ia = fa.inside(px, pz), ib = fb.inside(px, pz);
      na += ia;
      nb += ib;
      nab += ia && ib;
    }
  SampledOverlap s;
  s.area_a = na * hx * hz;
  s.area_b = nb * hx * hz;
  s.area_both = nab * hx * hz;
  const double y0 = std::min(a.y - a.height, b.y - b.height), y1 = std::max(a.y, b.y);
  const double hy = (y1 - y0) / m;
  long ma = 0, mb = 0, mab = 0;
  for (int j = 0; j < m; ++j) {
    const double py = y0 + (j + u01()) * hy;
    const bool ia = py >= a.y - a.height && py <= a.y, ib = py >= b.y - b.height && py <= b.y;
    ma += ia;
    mb += ib;
    mab += ia && ib;
  }
  s.h_a = ma * hy;
  s.h_b = mb * hy;
  s.h_both = mab * hy;
  return s;
}

CameraBox3D randomBox(std::mt19937& rng, double cx, double cz) {
  std::uniform_real_distribution<double> len(0.5, 5.0), wid(0.4, 2.5), ang(-M_PI, M_PI),
      yb(1.0, 2.0), hgt(0.5, 2.0);
  CameraBox3D b;
  b.x = cx;
  b.z = cz;
  b.y = yb(rng);
  b.height = hgt(rng);
  b.length = len(rng);
  b.width = wid(rng);
  b.rotation_y = ang(rng);
  return b;
}

}  // namespace

TEST(ImageBoxOverlap, HandComputed) {
  const ImageBox a{0, 0, 10, 10}, b{5, 0, 15, 10};
  EXPECT_DOUBLE_EQ(imageBoxOverlap(a, b), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(imageBoxOverlap(a, b, OverlapCriterion::kFirst), 0.5);
  const ImageBox small{2, 2, 4, 4};
  EXPECT_DOUBLE_EQ(imageBoxOverlap(small, a, OverlapCriterion::kFirst), 1.0);
  EXPECT_DOUBLE_EQ(imageBoxOverlap(small, a), 4.0 / 100.0);
  EXPECT_DOUBLE_EQ(imageBoxOverlap(a, ImageBox{10, 0, 20, 10}), 0.0);  // touching edges
  EXPECT_DOUBLE_EQ(imageBoxOverlap(a, ImageBox{20, 20, 30, 30}), 0.0);
}

TEST(RotatedBoxIou, SimpleCases) {
  CameraBox3D a;
  a.x = 1;
  a.y = 1.5;
  a.z = 10;
  a.height = 1.5;
  a.width = 2;
  a.length = 4;
  a.rotation_y = 0.3;
  EXPECT_NEAR(rotatedBoxIouBev(a, a), 1.0, 1e-12);
  EXPECT_NEAR(rotatedBoxIou3d(a, a), 1.0, 1e-12);
  // Same footprint rotated by pi: identical.
  CameraBox3D flipped = a;
  flipped.rotation_y = a.rotation_y + M_PI;
  EXPECT_NEAR(rotatedBoxIouBev(a, flipped), 1.0, 1e-9);
  // Half the height overlapping: BEV 1, 3D 1/3 (intersection h/2 over union 3h/2).
  CameraBox3D up = a;
  up.y = a.y - a.height / 2;
  EXPECT_NEAR(rotatedBoxIouBev(a, up), 1.0, 1e-12);
  EXPECT_NEAR(rotatedBoxIou3d(a, up), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(rotatedBoxIou3d(up, a, OverlapCriterion::kFirst), 0.5, 1e-12);
  // No vertical overlap.
  CameraBox3D above = a;
  above.y = a.y - a.height - 0.1;
  EXPECT_EQ(rotatedBoxIou3d(a, above), 0.0);
  // Far apart.
  CameraBox3D far = a;
  far.x += 10;
  EXPECT_EQ(rotatedBoxIouBev(a, far), 0.0);
  // Axis-aligned shift by half the length: intersection 2 x 2 = 4, union 12.
  CameraBox3D aligned = a;
  aligned.rotation_y = 0;
  CameraBox3D moved = aligned;
  moved.x += 2;
  EXPECT_NEAR(rotatedBoxIouBev(aligned, moved), 4.0 / 12.0, 1e-12);
  EXPECT_NEAR(rotatedFootprintIntersectionArea(aligned, moved), 4.0, 1e-12);
  // A square rotated by 45 degrees against itself: octagon of area 8 (sqrt2 - 1) * (s/2)^2 * ...
  CameraBox3D sq = aligned;
  sq.length = sq.width = 2;
  CameraBox3D sq45 = sq;
  sq45.rotation_y = M_PI / 4;
  const double octagon = 8.0 * (std::sqrt(2.0) - 1.0);  // regular octagon with inradius 1
  EXPECT_NEAR(rotatedFootprintIntersectionArea(sq, sq45), octagon, 1e-9);
  // Degenerate boxes.
  CameraBox3D empty = a;
  empty.length = 0;
  EXPECT_EQ(rotatedBoxIouBev(a, empty), 0.0);
}

TEST(RotatedBoxIou, MatchesDenseSamplingOnRandomPairs) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> off(-2.5, 2.5);
  int overlapping = 0;
  double max_err_bev = 0, max_err_3d = 0;
  for (int trial = 0; trial < 30; ++trial) {
    CameraBox3D a = randomBox(rng, 3.0, 15.0);
    CameraBox3D b = randomBox(rng, 3.0 + off(rng), 15.0 + off(rng));
    if (trial % 5 == 0) b.rotation_y = a.rotation_y;             // parallel edges
    if (trial % 7 == 0) b.rotation_y = a.rotation_y + M_PI / 2;  // perpendicular
    if (trial % 9 == 0) {
      b.x = a.x;
      b.z = a.z;
    }  // same centre
    const SampledOverlap s = sampleOverlap(a, b, 2000, 200000, rng);
    const double ref_bev = s.area_both / (s.area_a + s.area_b - s.area_both);
    const double inter_vol = s.area_both * s.h_both;
    const double ref_3d = inter_vol / (s.area_a * s.h_a + s.area_b * s.h_b - inter_vol);
    const double bev = rotatedBoxIouBev(a, b), iou3d = rotatedBoxIou3d(a, b);
    EXPECT_NEAR(bev, ref_bev, 1e-3) << "trial " << trial;
    EXPECT_NEAR(iou3d, ref_3d, 1e-3) << "trial " << trial;
    EXPECT_NEAR(rotatedFootprintIntersectionArea(a, b), s.area_both, 1e-2) << "trial " << trial;
    overlapping += ref_bev > 0.05;
    max_err_bev = std::max(max_err_bev, std::abs(bev - ref_bev));
    max_err_3d = std::max(max_err_3d, std::abs(iou3d - ref_3d));
  }
  RecordProperty("max_error_bev", std::to_string(max_err_bev));
  RecordProperty("max_error_3d", std::to_string(max_err_3d));
  EXPECT_GE(overlapping, 15);  // the pairs do exercise partial overlaps
}

TEST(RotatedBoxIou, FootprintMatchesCalibrationCorners) {
  // The footprint must be the ground-plane projection of KITTI's 3D box corners.
  KittiObject o;
  o.type = "Car";
  o.location = Eigen::Vector3f(2.5f, 1.7f, 18.0f);
  o.height = 1.5f;
  o.width = 1.7f;
  o.length = 4.2f;
  for (float ry : {-2.9f, -1.57f, -0.4f, 0.0f, 0.8f, 2.2f}) {
    o.rotation_y = ry;
    const Eigen::Matrix<double, 3, 8> corners = KittiCalibration::boxCornersRect(o);
    const auto fp = groundFootprint(cameraBoxOf(o)).corners();
    for (const auto& p : fp) {
      double best = 1e9;
      for (int c = 0; c < 8; ++c)
        best = std::min(best, std::hypot(corners(0, c) - p[0], corners(2, c) - p[1]));
      EXPECT_LT(best, 1e-4) << "ry " << ry;
    }
  }
}
