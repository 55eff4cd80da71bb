// TriangleMesh: an indexed triangle mesh with one material per triangle, plus the primitive
// builders (boxes, cylinders, ellipsoids, extruded profiles) that the scene objects are made of.
// Coordinates follow the velodyne convention: x forward, y left, z up, metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "pcl_vote3deep/simulation/material.h"

namespace pcl_vote3deep {

class SimRandom;

class TriangleMesh {
 public:
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from outside
  std::vector<MaterialId> materials;       ///< one per triangle

  std::size_t numTriangles() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
  void clear();

  /// Adds one triangle / quad (two triangles) from explicit corners.
  void addTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                   MaterialId m);
  void addQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
               const Eigen::Vector3f& d, MaterialId m);
  /// Axis-aligned box [min, max] transformed by pose.
  void addBox(const Eigen::Vector3f& min, const Eigen::Vector3f& max, MaterialId m,
              const Eigen::Affine3f& pose = Eigen::Affine3f::Identity());
  /// Cylinder along the local z axis from z=0 to z=height, radius r, closed caps.
  void addCylinder(float radius, float height, int segments, MaterialId m,
                   const Eigen::Affine3f& pose = Eigen::Affine3f::Identity());
  /// Tapered cylinder (frustum) from radius r0 at z=0 to r1 at z=height.
  void addFrustum(float r0, float r1, float height, int segments, MaterialId m,
                  const Eigen::Affine3f& pose = Eigen::Affine3f::Identity());
  /// Ellipsoid with semi-axes (a, b, c) about the origin; if rng is given each vertex is
  /// displaced radially by a relative noise of `noise` (irregular foliage).
  void addEllipsoid(const Eigen::Vector3f& semi_axes, int rings, int segments, MaterialId m,
                    const Eigen::Affine3f& pose = Eigen::Affine3f::Identity(),
                    SimRandom* rng = nullptr, float noise = 0.0f);
  /// Prism: a closed polygon in the local x-z plane (profile, counter-clockwise seen from +y)
  /// extruded along y from -half_width to +half_width.  Car bodies are made this way.
  void addExtrudedProfile(const std::vector<Eigen::Vector2f>& profile_xz, float half_width,
                          MaterialId m, const Eigen::Affine3f& pose = Eigen::Affine3f::Identity());

  /// Appends another mesh transformed by pose.
  void append(const TriangleMesh& other, const Eigen::Affine3f& pose = Eigen::Affine3f::Identity());
  /// Transforms every vertex in place.
  void transform(const Eigen::Affine3f& pose);
  /// Axis-aligned bounds of all vertices (empty box if no vertices).
  Eigen::AlignedBox3f bounds() const;
  /// Total surface area (m^2).
  double area() const;
};

}  // namespace pcl_vote3deep
