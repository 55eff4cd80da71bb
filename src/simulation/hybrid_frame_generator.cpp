// HybridFrameGenerator: simulated objects inserted into real scans (see the header).
#include "pcl_vote3deep/simulation/hybrid_frame_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/label_annotation.h"
#include "pcl_vote3deep/simulation/object_factory.h"
#include "pcl_vote3deep/simulation/ray_caster.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

namespace {

/// The rays of the pattern as one flat direction array plus their azimuths.
struct RaySet {
  std::vector<float> dirs;     // 3 per ray
  std::vector<float> azimuth;  // per ray
  std::vector<float> range;    // per ray, +inf for no-return rays
};

RaySet makeRaySet(const BackgroundRayPattern& pattern) {
  RaySet rs;
  const auto& rays = pattern.rays();
  rs.dirs.resize(3 * rays.size());
  rs.azimuth.resize(rays.size());
  rs.range.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector3f& d = rays[i].direction;
    rs.dirs[3 * i] = d.x();
    rs.dirs[3 * i + 1] = d.y();
    rs.dirs[3 * i + 2] = d.z();
    rs.azimuth[i] = std::atan2(d.y(), d.x());
    rs.range[i] = rays[i].range;
  }
  return rs;
}

/// Indices of the rays whose azimuth can meet the object's box.
std::vector<int> raysInSector(const RaySet& rs, const OrientedBox& box) {
  const float dist = std::hypot(box.bottom_center.x(), box.bottom_center.y());
  const float half_diag = 0.5f * std::hypot(box.length, box.width) + 0.2f;
  std::vector<int> out;
  if (dist <= half_diag) {
    out.resize(rs.azimuth.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<int>(i);
    return out;
  }
  const float centre = std::atan2(box.bottom_center.y(), box.bottom_center.x());
  const float half = std::asin(std::min(1.0f, half_diag / dist)) + 0.01f;
  for (std::size_t i = 0; i < rs.azimuth.size(); ++i)
    if (std::abs(wrapAngle(rs.azimuth[i] - centre)) <= half) out.push_back(static_cast<int>(i));
  return out;
}

/// Casts the selected rays against one object alone; t = +inf for misses.
std::vector<float> castAgainst(const SceneObject& object, const RaySet& rs,
                               const std::vector<int>& selection, float t_max) {
  RayCaster caster;
  caster.addMesh(object.worldMesh(), 0);
  caster.commit();
  std::vector<float> dirs(3 * selection.size());
  for (std::size_t k = 0; k < selection.size(); ++k)
    for (int c = 0; c < 3; ++c) dirs[3 * k + c] = rs.dirs[3 * selection[k] + c];
  std::vector<RayHit> hits(selection.size());
  if (!selection.empty())
    caster.intersect(Eigen::Vector3f::Zero(), dirs.data(), selection.size(), t_max, hits.data());
  std::vector<float> t(selection.size(), std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < selection.size(); ++k)
    if (hits[k].hit()) t[k] = hits[k].t;
  return t;
}

bool isVehicle(ObjectClass c) {
  return c == ObjectClass::Car || c == ObjectClass::Van || c == ObjectClass::Truck;
}

ObjectClass sampleClass(const ClassMix& mix, SimRandom& rng) {
  const std::pair<float, ObjectClass> w[] = {{mix.car, ObjectClass::Car},
                                             {mix.van, ObjectClass::Van},
                                             {mix.truck, ObjectClass::Truck},
                                             {mix.pedestrian, ObjectClass::Pedestrian},
                                             {mix.person_sitting, ObjectClass::PersonSitting},
                                             {mix.cyclist, ObjectClass::Cyclist},
                                             {mix.misc, ObjectClass::Misc}};
  float total = 0;
  for (const auto& e : w) total += std::max(0.0f, e.first);
  if (total <= 0) return ObjectClass::Car;
  float u = static_cast<float>(rng.uniform()) * total;
  for (const auto& e : w) {
    u -= std::max(0.0f, e.first);
    if (u < 0) return e.second;
  }
  return ObjectClass::Car;
}

}  // namespace

HybridFrameGenerator::HybridFrameGenerator(const SimulationConfig& config,
                                           const HybridParameters& params)
    : config_(config), params_(params), lidar_(Hdl64eSensor(config.sensor)) {}

HybridFrame HybridFrameGenerator::castAndLabel(const pcl::PointCloud<pcl::PointXYZI>& background,
                                               const std::vector<KittiObject>& real_labels,
                                               const KittiCalibration& calib,
                                               const BackgroundRayPattern& pattern,
                                               const std::vector<SceneObject>& objects,
                                               std::uint64_t seed, int frame) const {
  HybridFrame out;
  out.background_points = background.size();
  out.rays = pattern.rays().size();
  out.no_return_rays = pattern.numNoReturnRays();
  const RaySet rs = makeRaySet(pattern);
  const float t_max = config_.sensor.max_range * 1.01f;
  const std::size_t n_rays = pattern.rays().size();
  const float inf = std::numeric_limits<float>::infinity();

  // First hit among the inserted objects (each cast alone, within its azimuth sector) and the
  // rays each object would receive without the others.
  std::vector<float> first_t(n_rays, inf);
  std::vector<int> first_obj(n_rays, -1);
  std::vector<int> potential(objects.size(), 0);
  for (std::size_t j = 0; j < objects.size(); ++j) {
    const std::vector<int> sel = raysInSector(rs, objects[j].labelBox());
    const std::vector<float> t = castAgainst(objects[j], rs, sel, t_max);
    for (std::size_t k = 0; k < sel.size(); ++k) {
      if (!std::isfinite(t[k])) continue;
      ++potential[j];
      if (t[k] < first_t[sel[k]]) {
        first_t[sel[k]] = t[k];
        first_obj[sel[k]] = static_cast<int>(j);
      }
    }
  }

  // A ray is taken over by an inserted surface unless its real return lies clearly in front.
  std::vector<char> removed(background.size(), 0);
  std::vector<float> cast_dirs;
  std::vector<std::uint8_t> cast_lasers;
  std::vector<int> blocked_by(objects.size(), 0), blocked_no_return(objects.size(), 0);
  for (std::size_t i = 0; i < n_rays; ++i) {
    if (first_obj[i] < 0) continue;
    if (rs.range[i] < first_t[i] - params_.occlusion_tolerance) continue;
    const ScanRay& ray = pattern.rays()[i];
    if (ray.hasReturn()) {
      removed[ray.point_index] = 1;
    } else {
      ++blocked_no_return[first_obj[i]];
    }
    ++blocked_by[first_obj[i]];
    cast_dirs.insert(cast_dirs.end(), rs.dirs.begin() + 3 * i, rs.dirs.begin() + 3 * i + 3);
    cast_lasers.push_back(static_cast<std::uint8_t>(std::clamp(ray.ring, 0, 255)));
  }

  // The simulator's return model on the taken-over rays.
  Scene scene;
  scene.objects = objects;
  scene.frame = frame;
  scene.seed = seed;
  RayCaster caster;
  for (std::size_t j = 0; j < objects.size(); ++j)
    caster.addMesh(objects[j].worldMesh(), static_cast<int>(j));
  caster.commit();
  SimulatedScan scan;
  scan.object_points.assign(objects.size(), 0);
  if (!cast_dirs.empty())
    lidar_.castRays(caster, scene, Eigen::Vector3f::Zero(), cast_dirs, cast_lasers,
                    FrameSimulator::noiseSeed(seed, frame) ^ 0x4859425249440000ull /* HYBRID */,
                    scan);

  // Output cloud: the real points that stay, then the inserted objects' returns.
  auto& cloud = out.frame.cloud;
  cloud.reserve(background.size() + scan.cloud.size());
  for (std::size_t i = 0; i < background.size(); ++i) {
    if (removed[i]) {
      ++out.removed_points;
      continue;
    }
    cloud.push_back(background[i]);
    out.point_source.push_back(-1);
  }
  for (std::size_t k = 0; k < scan.cloud.size(); ++k) {
    cloud.push_back(scan.cloud[k]);
    out.point_source.push_back(scan.point_object[k]);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  out.added_points = scan.cloud.size();
  out.frame.rays_cast = n_rays;
  out.frame.scene_triangles = scene.numTriangles();

  // Labels: the real ones as they are, the inserted ones by the simulator's labeller.
  out.frame.labels = real_labels;
  const KittiLabeler labeler(calib, config_.labeling);
  for (std::size_t j = 0; j < objects.size(); ++j) {
    InsertedObject ins;
    ins.object = objects[j];
    ins.returns = j < scan.object_points.size() ? scan.object_points[j] : 0;
    ins.rays_hitting = blocked_by[j];
    ins.no_return_rays_hitting = blocked_no_return[j];
    ins.visible_fraction =
        potential[j] > 0 ? static_cast<float>(blocked_by[j]) / static_cast<float>(potential[j])
                         : 0.0f;
    SimRandom annotation = annotationRandom(FrameSimulator::noiseSeed(seed, frame), j);
    ins.label =
        labeler.labelObject(objects[j], ins.visible_fraction, ins.returns, nullptr, &annotation);
    if (ins.label) out.frame.labels.push_back(*ins.label);
    out.inserted.push_back(std::move(ins));
  }
  return out;
}

HybridFrame HybridFrameGenerator::insert(const pcl::PointCloud<pcl::PointXYZI>& background,
                                         const std::vector<KittiObject>& real_labels,
                                         const KittiCalibration& calib,
                                         const std::vector<SceneObject>& objects,
                                         std::uint64_t seed, int frame) const {
  BackgroundRayPattern pattern(ray_params_);
  pattern.compute(background);
  BackgroundGroundPlane ground(ground_params_);
  const bool found = ground.compute(background);
  HybridFrame out = castAndLabel(background, real_labels, calib, pattern, objects, seed, frame);
  out.ground = ground.plane();
  out.ground_found = found;
  return out;
}

HybridFrame HybridFrameGenerator::generate(const pcl::PointCloud<pcl::PointXYZI>& background,
                                           const std::vector<KittiObject>& real_labels,
                                           const KittiCalibration& calib, std::uint64_t seed,
                                           int frame) const {
  BackgroundGroundPlane ground(ground_params_);
  const bool found = ground.compute(background);
  BackgroundRayPattern pattern(ray_params_);
  pattern.compute(background);
  std::vector<SceneObject> objects;
  if (found) {
    const RaySet rs = makeRaySet(pattern);
    const float t_max = config_.sensor.max_range * 1.01f;
    BackgroundFreeSpace free_space(background, ground, params_.free_space);

    // Labelled real objects: reserved, and their points must stay (mostly) visible.
    std::vector<std::vector<int>> label_points;
    std::vector<int> point_label(background.size(), -1);
    for (const auto& label : real_labels) {
      if (label.isDontCare() || label.length <= 0 || std::abs(label.location.z()) > 500) continue;
      const OrientedBox box = sensorBoxFromLabel(label, calib);
      free_space.reserve(box);
      const int id = static_cast<int>(label_points.size());
      label_points.emplace_back();
      for (std::size_t i = 0; i < background.size(); ++i)
        if (point_label[i] < 0 && box.contains(background[i].getVector3fMap(), 0.1f)) {
          point_label[i] = id;
          label_points.back().push_back(static_cast<int>(i));
        }
    }

    SimRandom rng(seed, static_cast<std::uint64_t>(frame), 0x48594252ull /* "HYBR" */);
    const int wanted = rng.uniformInt(params_.min_objects, params_.max_objects);
    const float max_az = params_.max_abs_azimuth_deg * static_cast<float>(kPi) / 180.0f;
    for (int n = 0; n < wanted; ++n) {
      const ObjectClass cls = sampleClass(config_.scene.class_mix, rng);
      SceneObject object = ObjectFactory::makeRandom(cls, rng);
      for (int attempt = 0; attempt < params_.attempts_per_object; ++attempt) {
        // Uniform in area over the window (more objects far away, as on real streets).
        const float r2min = params_.min_range * params_.min_range;
        const float r2max = params_.max_range * params_.max_range;
        const float r = std::sqrt(static_cast<float>(rng.uniform(r2min, r2max)));
        const float az = static_cast<float>(rng.uniform(-max_az, max_az));
        const float x = r * std::cos(az), y = r * std::sin(az);
        float yaw;
        if ((isVehicle(cls) || cls == ObjectClass::Cyclist) &&
            rng.bernoulli(params_.aligned_vehicle_fraction))
          yaw = (rng.bernoulli(0.5) ? 0.0f : static_cast<float>(kPi)) +
                static_cast<float>(rng.normal(0.0, 0.08));
        else
          yaw = static_cast<float>(rng.uniform(-kPi, kPi));
        object.position = Eigen::Vector3f(x, y, ground.localHeight(x, y));
        object.yaw = wrapAngle(yaw);
        const OrientedBox box = object.labelBox();
        if (!free_space.isFree(box)) continue;

        // Enough rays must reach it, and it must not hide labelled real objects.
        const std::vector<int> sel = raysInSector(rs, box);
        const std::vector<float> t = castAgainst(object, rs, sel, t_max);
        int reaching = 0;
        std::vector<int> hidden(label_points.size(), 0);
        for (std::size_t k = 0; k < sel.size(); ++k) {
          if (!std::isfinite(t[k])) continue;
          const int i = sel[k];
          if (rs.range[i] < t[k] - params_.occlusion_tolerance) continue;
          ++reaching;
          const ScanRay& ray = pattern.rays()[i];
          if (ray.hasReturn() && point_label[ray.point_index] >= 0)
            ++hidden[point_label[ray.point_index]];
        }
        if (reaching < 2 * params_.min_object_returns) continue;
        bool hides_label = false;
        for (std::size_t l = 0; l < label_points.size(); ++l)
          if (!label_points[l].empty() &&
              hidden[l] > params_.max_hidden_label_fraction * label_points[l].size())
            hides_label = true;
        if (hides_label) continue;
        free_space.reserve(box);
        objects.push_back(object);
        break;
      }
    }
  }
  HybridFrame out = castAndLabel(background, real_labels, calib, pattern, objects, seed, frame);
  // Objects that ended up with too few returns (dropouts, mutual occlusion) stay in the cloud
  // and are labelled by the labeller's own rules (DontCare / not labelled), as in full frames.
  out.ground = ground.plane();
  out.ground_found = found;
  return out;
}

}  // namespace pcl_vote3deep
