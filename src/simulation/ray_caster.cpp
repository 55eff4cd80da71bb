// RayCaster on Embree 3: one triangle geometry per object, 16-wide packet casting.
#include "pcl_vote3deep/simulation/ray_caster.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "pcl_vote3deep/simulation/scene.h"

namespace pcl_vote3deep {

namespace {

// One Embree device for the process.  Builds run single-threaded ("threads=1"): the simulator
// parallelises across frames with OpenMP, so per-build threading would only oversubscribe.
RTCDevice sharedDevice() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("threads=1,set_affinity=0");
    if (!d) throw std::runtime_error("RayCaster: cannot create the Embree device");
    return d;
  }();
  return device;
}

}  // namespace

struct RayCaster::Impl {
  RTCScene scene = nullptr;
  bool committed = false;
  std::size_t triangles = 0;
  std::vector<int> object_ids;                     // per Embree geometry id
  std::vector<std::vector<MaterialId>> materials;  // per Embree geometry id

  ~Impl() { release(); }
  void release() {
    if (scene) rtcReleaseScene(scene);
    scene = nullptr;
    committed = false;
    triangles = 0;
    object_ids.clear();
    materials.clear();
  }
  void fillHit(unsigned geom, unsigned prim, float t, float ngx, float ngy, float ngz, float dx,
               float dy, float dz, RayHit& out) const {
    out.t = t;
    out.object = object_ids[geom];
    out.triangle = static_cast<int>(prim);
    out.material = materials[geom][prim];
    Eigen::Vector3f n(ngx, ngy, ngz);
    const float len = n.norm();
    n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 0, 1);
    if (n.x() * dx + n.y() * dy + n.z() * dz > 0.0f) n = -n;
    out.normal = n;
  }
  void ensureScene() {
    if (!scene) {
      scene = rtcNewScene(sharedDevice());
      rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
      rtcSetSceneFlags(scene, RTC_SCENE_FLAG_NONE);
    }
  }
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {}
RayCaster::~RayCaster() = default;

void RayCaster::clear() { impl_->release(); }

void RayCaster::addMesh(const TriangleMesh& mesh, int object_id) {
  if (object_id < 0) throw std::invalid_argument("RayCaster::addMesh: object id must be >= 0");
  if (mesh.triangles.empty()) return;
  impl_->ensureScene();
  impl_->committed = false;
  RTCGeometry geom = rtcNewGeometry(sharedDevice(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    v[3 * i] = mesh.vertices[i].x();
    v[3 * i + 1] = mesh.vertices[i].y();
    v[3 * i + 2] = mesh.vertices[i].z();
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    idx[3 * i] = static_cast<unsigned>(mesh.triangles[i][0]);
    idx[3 * i + 1] = static_cast<unsigned>(mesh.triangles[i][1]);
    idx[3 * i + 2] = static_cast<unsigned>(mesh.triangles[i][2]);
  }
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  if (impl_->object_ids.size() <= id) {
    impl_->object_ids.resize(id + 1, -1);
    impl_->materials.resize(id + 1);
  }
  impl_->object_ids[id] = object_id;
  impl_->materials[id] = mesh.materials;
  impl_->materials[id].resize(mesh.triangles.size(), MaterialId::Asphalt);
  impl_->triangles += mesh.triangles.size();
}

void RayCaster::commit() {
  impl_->ensureScene();
  rtcCommitScene(impl_->scene);
  const RTCError err = rtcGetDeviceError(sharedDevice());
  if (err != RTC_ERROR_NONE)
    throw std::runtime_error("RayCaster::commit: Embree error " + std::to_string(err));
  impl_->committed = true;
}

void RayCaster::build(const Scene& scene) {
  clear();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    addMesh(scene.objects[i].worldMesh(), static_cast<int>(i));
  commit();
}

bool RayCaster::committed() const { return impl_->committed; }
std::size_t RayCaster::numTriangles() const { return impl_->triangles; }

void RayCaster::intersect(const Eigen::Vector3f& origin, const float* dirs, std::size_t n,
                          float t_max, RayHit* hits) const {
  if (!impl_->committed) throw std::logic_error("RayCaster::intersect: scene not committed");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (std::size_t base = 0; base < n; base += 16) {
    const std::size_t m = std::min<std::size_t>(16, n - base);
    for (std::size_t k = 0; k < 16; ++k) {
      const bool on = k < m;
      valid[k] = on ? -1 : 0;
      const float* d = dirs + 3 * (base + (on ? k : 0));
      rh.ray.org_x[k] = origin.x();
      rh.ray.org_y[k] = origin.y();
      rh.ray.org_z[k] = origin.z();
      rh.ray.dir_x[k] = d[0];
      rh.ray.dir_y[k] = d[1];
      rh.ray.dir_z[k] = d[2];
      rh.ray.tnear[k] = 0.0f;
      rh.ray.tfar[k] = t_max;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &context, &rh);
    for (std::size_t k = 0; k < m; ++k) {
      RayHit& h = hits[base + k];
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
        h = RayHit();
        continue;
      }
      impl_->fillHit(rh.hit.geomID[k], rh.hit.primID[k], rh.ray.tfar[k], rh.hit.Ng_x[k],
                     rh.hit.Ng_y[k], rh.hit.Ng_z[k], rh.ray.dir_x[k], rh.ray.dir_y[k],
                     rh.ray.dir_z[k], h);
    }
  }
}

RayHit RayCaster::intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                            float t_max) const {
  if (!impl_->committed) throw std::logic_error("RayCaster::intersect: scene not committed");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = origin.x();
  rh.ray.org_y = origin.y();
  rh.ray.org_z = origin.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = t_max;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  RayHit h;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
    impl_->fillHit(rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z,
                   dir.x(), dir.y(), dir.z(), h);
  return h;
}

bool RayCaster::occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                         float t_max) const {
  if (!impl_->committed) throw std::logic_error("RayCaster::occluded: scene not committed");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.dir_x = dir.x();
  ray.dir_y = dir.y();
  ray.dir_z = dir.z();
  ray.tnear = 1e-4f;
  ray.tfar = t_max;
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

}  // namespace pcl_vote3deep
