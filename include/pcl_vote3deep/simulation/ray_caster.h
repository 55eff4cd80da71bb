// RayCaster: an Embree 3 scene over triangle meshes (one geometry per scene object) with
// packet ray casting (rtcIntersect16) for scans and single rays for visibility tests.
// Build it once per frame, then cast from any number of threads (casting is const).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "pcl_vote3deep/simulation/material.h"
#include "pcl_vote3deep/simulation/triangle_mesh.h"

namespace pcl_vote3deep {

struct Scene;

/// First hit of a ray.  object < 0: no hit.
struct RayHit {
  float t = 0.0f;                   ///< distance along the (unit) direction
  int object = -1;                  ///< id given to addMesh (scene object index for build(Scene))
  int triangle = -1;                ///< triangle index within that mesh
  Eigen::Vector3f normal{0, 0, 1};  ///< unit geometric normal, facing the ray origin
  MaterialId material = MaterialId::Asphalt;
  bool hit() const { return object >= 0; }
};

class RayCaster {
 public:
  RayCaster();
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Drops all geometry.
  void clear();
  /// Adds a mesh already in the world frame under an object id (>= 0).  The mesh is copied.
  void addMesh(const TriangleMesh& world_mesh, int object_id);
  /// Commits the acceleration structure; required before casting.
  void commit();
  /// clear() + every object of the scene (id = its index) + commit().
  void build(const Scene& scene);

  bool committed() const;
  std::size_t numTriangles() const;

  /// Casts n rays from one origin; dirs holds 3 floats per ray (unit length).  Hits beyond
  /// t_max are misses.  Uses 16-wide packets.
  void intersect(const Eigen::Vector3f& origin, const float* dirs, std::size_t n, float t_max,
                 RayHit* hits) const;
  /// One ray.
  RayHit intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_max) const;
  /// True if anything lies on the segment origin + t*dir, t in (0, t_max).
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_max) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pcl_vote3deep
