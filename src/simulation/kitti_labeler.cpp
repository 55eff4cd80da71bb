// KittiLabeler: KITTI label lines from simulated objects.
#include "pcl_vote3deep/simulation/kitti_labeler.h"

#include <algorithm>
#include <cmath>

#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/simulation/label_annotation.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

KittiLabeler::KittiLabeler(const KittiCalibration& calib, const LabelingParameters& params)
    : calib_(calib), params_(params) {}

std::optional<KittiObject> KittiLabeler::boxToLabel(const OrientedBox& box,
                                                    const std::string& type) const {
  KittiObject o = labelFromSensorBox(box, type, calib_);
  const auto full = calib_.projectBoxToImageUnclipped(o);
  if (!full) return std::nullopt;
  const auto clipped = calib_.projectBoxToImage(o);
  if (!clipped) return std::nullopt;
  const Eigen::Vector4d& f = *full;
  const Eigen::Vector4d& c = *clipped;
  if (c[2] - c[0] < 1.0 || c[3] - c[1] < 1.0) return std::nullopt;
  const double area_full = std::max(1e-9, (f[2] - f[0]) * (f[3] - f[1]));
  const double area_in = (c[2] - c[0]) * (c[3] - c[1]);
  o.truncation = static_cast<float>(std::clamp(1.0 - area_in / area_full, 0.0, 1.0));
  o.bbox = c.cast<float>();
  o.occlusion = 0;
  return o;
}

float KittiLabeler::visibleFraction(const Scene& scene, int object_index, const RayCaster& caster,
                                    std::uint64_t seed, const Eigen::Vector3f& origin) const {
  if (object_index < 0 || static_cast<std::size_t>(object_index) >= scene.objects.size())
    return 0.0f;
  const TriangleMesh mesh = scene.objects[object_index].worldMesh();
  if (mesh.triangles.empty()) return 0.0f;
  // Area-weighted sampling of the surface.
  std::vector<double> cdf(mesh.triangles.size());
  double total = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    total += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                       .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                       .norm();
    cdf[i] = total;
  }
  if (total <= 0.0) return 0.0f;
  SimRandom rng(seed, 0x56495349ull /* "VISI" */, static_cast<std::uint64_t>(object_index));
  const int n = std::max(1, params_.visibility_samples);
  int visible = 0;
  for (int s = 0; s < n; ++s) {
    const double r = rng.uniform() * total;
    const std::size_t ti = std::min<std::size_t>(
        std::lower_bound(cdf.begin(), cdf.end(), r) - cdf.begin(), cdf.size() - 1);
    const auto& t = mesh.triangles[ti];
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1.0) {
      a = 1.0 - a;
      b = 1.0 - b;
    }
    const Eigen::Vector3f p = mesh.vertices[t[0]] +
                              static_cast<float>(a) * (mesh.vertices[t[1]] - mesh.vertices[t[0]]) +
                              static_cast<float>(b) * (mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    Eigen::Vector3f d = p - origin;
    const float dist = d.norm();
    if (dist < 1e-3f) {
      ++visible;
      continue;
    }
    d /= dist;
    const RayHit h = caster.intersect(origin, d, dist + 0.05f);
    // Visible unless another object is hit first (self-occlusion is not occlusion).
    if (!h.hit() || h.object == object_index || h.t >= dist - 0.02f) ++visible;
  }
  return static_cast<float>(visible) / static_cast<float>(n);
}

int KittiLabeler::occlusionLevel(float v) const {
  if (v >= params_.occlusion0_min_visible) return 0;
  if (v >= params_.occlusion1_min_visible) return 1;
  return 2;
}

KittiObject KittiLabeler::dontCare(const Eigen::Vector4d& bbox) {
  return dontCareLabel(bbox.cast<float>());
}

std::optional<KittiObject> KittiLabeler::labelObject(const SceneObject& object,
                                                     float visible_fraction, int num_points,
                                                     const Scene* scene,
                                                     SimRandom* annotation) const {
  if (!object.isLabelled()) return std::nullopt;
  const OrientedBox tight = object.labelBox();
  const OrientedBox drawn =
      annotation ? annotatedLabelBox(tight, object.object_class, *annotation) : tight;
  const OrientedBox box = scene ? scene->toSensorFrame(drawn) : drawn;
  auto label = boxToLabel(box, kittiTypeName(object.object_class));
  if (!label) return std::nullopt;
  if (visible_fraction <= 0.0f && num_points <= 0) return std::nullopt;  // fully hidden
  if (label->location.z() > params_.max_label_depth ||
      label->bboxHeight() < params_.min_bbox_height || num_points < params_.min_points)
    return dontCare(label->bbox.cast<double>());
  label->occlusion = occlusionLevel(visible_fraction);
  return label;
}

std::vector<KittiObject> KittiLabeler::label(const Scene& scene, const RayCaster& caster,
                                             const SimulatedScan& scan, std::uint64_t seed) const {
  std::vector<KittiObject> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (!o.isLabelled()) continue;
    if (!boxToLabel(scene.toSensorFrame(o.labelBox()), kittiTypeName(o.object_class)))
      continue;  // not in view
    const int pts = i < scan.object_points.size() ? scan.object_points[i] : 0;
    const float vis = visibleFraction(scene, static_cast<int>(i), caster, seed);
    SimRandom annotation = annotationRandom(seed, i);
    auto l = labelObject(o, vis, pts, &scene, &annotation);
    if (l) out.push_back(*l);
  }
  // KITTI lists real objects before DontCare regions.
  std::stable_partition(out.begin(), out.end(),
                        [](const KittiObject& k) { return !k.isDontCare(); });
  return out;
}

}  // namespace pcl_vote3deep
