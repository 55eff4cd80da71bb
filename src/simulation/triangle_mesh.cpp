// TriangleMesh primitive builders.
#include "pcl_vote3deep/simulation/triangle_mesh.h"

#include <cmath>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

namespace {}

void TriangleMesh::clear() {
  vertices.clear();
  triangles.clear();
  materials.clear();
}

void TriangleMesh::addTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                               const Eigen::Vector3f& c, MaterialId m) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.emplace_back(base, base + 1, base + 2);
  materials.push_back(m);
}

void TriangleMesh::addQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                           const Eigen::Vector3f& c, const Eigen::Vector3f& d, MaterialId m) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  vertices.push_back(d);
  triangles.emplace_back(base, base + 1, base + 2);
  triangles.emplace_back(base, base + 2, base + 3);
  materials.push_back(m);
  materials.push_back(m);
}

void TriangleMesh::addBox(const Eigen::Vector3f& mn, const Eigen::Vector3f& mx, MaterialId m,
                          const Eigen::Affine3f& pose) {
  const int base = static_cast<int>(vertices.size());
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f p((i & 1) ? mx.x() : mn.x(), (i & 2) ? mx.y() : mn.y(),
                            (i & 4) ? mx.z() : mn.z());
    vertices.push_back(pose * p);
  }
  // Faces (outward, counter-clockwise): -x, +x, -y, +y, -z, +z.
  static const int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : kFaces) {
    triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
    triangles.emplace_back(base + f[0], base + f[2], base + f[3]);
    materials.push_back(m);
    materials.push_back(m);
  }
}

void TriangleMesh::addCylinder(float radius, float height, int segments, MaterialId m,
                               const Eigen::Affine3f& pose) {
  addFrustum(radius, radius, height, segments, m, pose);
}

void TriangleMesh::addFrustum(float r0, float r1, float height, int segments, MaterialId m,
                              const Eigen::Affine3f& pose) {
  if (segments < 3) segments = 3;
  const int base = static_cast<int>(vertices.size());
  for (int i = 0; i < segments; ++i) {
    const float a = kTwoPiF * static_cast<float>(i) / static_cast<float>(segments);
    const float c = std::cos(a), s = std::sin(a);
    vertices.push_back(pose * Eigen::Vector3f(r0 * c, r0 * s, 0.0f));
    vertices.push_back(pose * Eigen::Vector3f(r1 * c, r1 * s, height));
  }
  const int bottom = static_cast<int>(vertices.size());
  vertices.push_back(pose * Eigen::Vector3f(0, 0, 0));
  vertices.push_back(pose * Eigen::Vector3f(0, 0, height));
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = base + 2 * i, t0 = b0 + 1, b1 = base + 2 * j, t1 = b1 + 1;
    triangles.emplace_back(b0, b1, t1);
    triangles.emplace_back(b0, t1, t0);
    triangles.emplace_back(bottom, b1, b0);
    triangles.emplace_back(bottom + 1, t0, t1);
    for (int k = 0; k < 4; ++k) materials.push_back(m);
  }
}

void TriangleMesh::addEllipsoid(const Eigen::Vector3f& semi, int rings, int segments, MaterialId m,
                                const Eigen::Affine3f& pose, SimRandom* rng, float noise) {
  if (rings < 2) rings = 2;
  if (segments < 3) segments = 3;
  const int base = static_cast<int>(vertices.size());
  // Poles + (rings - 1) latitude circles.
  auto jitter = [&]() {
    return rng ? 1.0f + noise * static_cast<float>(rng->uniform(-1, 1)) : 1.0f;
  };
  vertices.push_back(pose * Eigen::Vector3f(0, 0, semi.z() * jitter()));
  for (int r = 1; r < rings; ++r) {
    const float th = kPiF * static_cast<float>(r) / static_cast<float>(rings);
    for (int s = 0; s < segments; ++s) {
      const float ph = kTwoPiF * static_cast<float>(s) / static_cast<float>(segments);
      const float k = jitter();
      vertices.push_back(pose * Eigen::Vector3f(semi.x() * std::sin(th) * std::cos(ph) * k,
                                                semi.y() * std::sin(th) * std::sin(ph) * k,
                                                semi.z() * std::cos(th) * k));
    }
  }
  vertices.push_back(pose * Eigen::Vector3f(0, 0, -semi.z() * jitter()));
  const int south = static_cast<int>(vertices.size()) - 1;
  auto ring = [&](int r, int s) { return base + 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    triangles.emplace_back(base, ring(1, s), ring(1, s + 1));
    materials.push_back(m);
    triangles.emplace_back(south, ring(rings - 1, s + 1), ring(rings - 1, s));
    materials.push_back(m);
  }
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      triangles.emplace_back(ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      triangles.emplace_back(ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
      materials.push_back(m);
      materials.push_back(m);
    }
  }
}

void TriangleMesh::addExtrudedProfile(const std::vector<Eigen::Vector2f>& profile, float hw,
                                      MaterialId m, const Eigen::Affine3f& pose) {
  const int n = static_cast<int>(profile.size());
  if (n < 3) return;
  const int base = static_cast<int>(vertices.size());
  for (const auto& p : profile) {
    vertices.push_back(pose * Eigen::Vector3f(p.x(), -hw, p.y()));
    vertices.push_back(pose * Eigen::Vector3f(p.x(), hw, p.y()));
  }
  // Side walls.
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    triangles.emplace_back(base + 2 * i, base + 2 * j, base + 2 * j + 1);
    triangles.emplace_back(base + 2 * i, base + 2 * j + 1, base + 2 * i + 1);
    materials.push_back(m);
    materials.push_back(m);
  }
  // Caps: fan triangulation (profiles are convex-ish; concave ones are split by the caller).
  for (int i = 1; i + 1 < n; ++i) {
    triangles.emplace_back(base, base + 2 * (i + 1), base + 2 * i);
    triangles.emplace_back(base + 1, base + 2 * i + 1, base + 2 * (i + 1) + 1);
    materials.push_back(m);
    materials.push_back(m);
  }
}

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Affine3f& pose) {
  const int base = static_cast<int>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(pose * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());
}

void TriangleMesh::transform(const Eigen::Affine3f& pose) {
  for (auto& v : vertices) v = pose * v;
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

double TriangleMesh::area() const {
  double a = 0.0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return a;
}

}  // namespace pcl_vote3deep
