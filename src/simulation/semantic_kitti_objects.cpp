// SemanticKITTI instances as KITTI-convention objects (see semantic_kitti_objects.h).
#include "pcl_vote3deep/simulation/semantic_kitti_objects.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/kitti/kitti_benchmark.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/kitti/kitti_label_convention.h"

namespace pcl_vote3deep {

namespace {

/// The box of the points' extents at heading `yaw`, bottom at `bottom`.
OrientedBox extentBox(const std::vector<Eigen::Vector3f>& points, float yaw, float bottom) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  float u0 = std::numeric_limits<float>::infinity(), u1 = -u0, v0 = u0, v1 = -u0, z1 = bottom;
  for (const auto& p : points) {
    const float u = c * p.x() + s * p.y(), v = -s * p.x() + c * p.y();
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    z1 = std::max(z1, p.z());
  }
  const float um = 0.5f * (u0 + u1), vm = 0.5f * (v0 + v1);
  OrientedBox b;
  b.bottom_center = Eigen::Vector3f(c * um - s * vm, s * um + c * vm, bottom);
  b.length = std::max(u1 - u0, 0.05f);
  b.width = std::max(v1 - v0, 0.05f);
  b.height = std::max(z1 - bottom, 0.05f);
  b.yaw = yaw;
  return b;
}

/// Azimuth of a ground-plane direction relative to `reference` (rad, in [-pi, pi]).
float relativeAzimuth(float x, float y, float reference) {
  return wrapAngle(std::atan2(y, x) - reference);
}

}  // namespace

float SemanticKittiObject::range() const { return box.bottom_center.head<2>().norm(); }

OrientedBox fitInstanceBox(const std::vector<Eigen::Vector3f>& points, const std::string& type,
                           std::optional<float> ground,
                           const SemanticKittiObjectParameters& params) {
  const BoxFitOptions& options = params.fit;
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(points.size());
  for (const auto& p : points)
    if (p.allFinite()) finite.push_back(p);
  if (finite.empty()) throw std::invalid_argument("fitInstanceBox: no finite point");
  Eigen::Vector2f centre = Eigen::Vector2f::Zero();
  float low = std::numeric_limits<float>::infinity();
  for (const auto& p : finite) centre += p.head<2>(), low = std::min(low, p.z());
  centre /= static_cast<float>(finite.size());
  const float bottom = ground ? *ground : low;
  // The heading from the points low on the object: a car's roof returns fill its footprint and
  // blur the L of its sides.
  std::vector<Eigen::Vector2f> flat;
  flat.reserve(finite.size());
  for (const auto& p : finite)
    if (p.z() < bottom + params.heading_band) flat.push_back(p.head<2>() - centre);
  if (static_cast<int>(flat.size()) < options.heading.min_points)
    for (const auto& p : finite) flat.push_back(p.head<2>() - centre);
  // The closeness criterion's rectangle repeats every quarter turn: +-45 deg covers them all.
  HeadingSearch search = options.heading;
  search.half_width = 0.25 * kPi;
  search.min_points = std::min(search.min_points, 3);
  const float heading = static_cast<float>(refineHeading(flat, 0.0, search));
  const auto prior = kittiLabelConvention(type);
  if (!prior) return extentBox(finite, wrapAngle(heading), bottom);

  BoxFitOptions fit = options;
  fit.heading.half_width = 0.0;
  const Eigen::Vector2f sensor = Eigen::Vector2f::Zero();
  OrientedBox best;
  double best_cost = std::numeric_limits<double>::infinity();
  auto tryHeading = [&](float yaw) {
    OrientedBox start;
    start.bottom_center = Eigen::Vector3f(centre.x(), centre.y(), bottom);
    start.length = prior->length.mean;
    start.width = prior->width.mean;
    start.height = prior->height.mean;
    start.yaw = yaw;
    const OrientedBox b = fitBox(finite, start, sensor, ground, *prior, fit);
    const double cost = boxFitCost(finite, b, sensor, *prior, fit);
    if (cost < best_cost) best = b, best_cost = cost;
  };
  // The closeness heading and a quarter turn on: which axis is the length is the prior's choice.
  tryHeading(heading);
  tryHeading(heading + 0.5f * kPiF);
  if (!std::isfinite(best_cost)) {  // no size within the prior's limits covers the points
    best.bottom_center = Eigen::Vector3f(centre.x(), centre.y(), bottom);
    best.length = prior->length.mean, best.width = prior->width.mean;
    best.height = prior->height.mean, best.yaw = heading;
  }
  best.yaw = wrapAngle(best.yaw);
  return best;
}

std::vector<SemanticKittiObject> semanticKittiObjects(
    const pcl::PointCloud<pcl::PointXYZI>& cloud,
    const std::vector<SemanticKittiPointLabel>& labels, const KittiCalibration& calib,
    const SemanticKittiObjectParameters& params) {
  if (labels.size() != cloud.size())
    throw std::invalid_argument("semanticKittiObjects: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(cloud.size()) + " points");
  // Instances by (class, id).
  std::map<std::pair<std::uint16_t, std::uint16_t>, pcl::Indices> groups;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const SemanticKittiPointLabel& l = labels[i];
    if (l.instance == 0 || !semanticKittiObjectType(l.semantic)) continue;
    groups[{l.semantic, l.instance}].push_back(static_cast<pcl::index_t>(i));
  }
  // The scan's vertical field of view, from its points' elevations.
  float elevation_min = std::numeric_limits<float>::infinity(), elevation_max = -elevation_min;
  std::vector<float> elevation(cloud.size()), azimuth(cloud.size()), range(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    range[i] = std::hypot(p.x, p.y);
    azimuth[i] = std::atan2(p.y, p.x);
    elevation[i] = std::atan2(p.z, range[i]);
    if (range[i] > 1.0f && std::isfinite(elevation[i]))
      elevation_min = std::min(elevation_min, elevation[i]),
      elevation_max = std::max(elevation_max, elevation[i]);
  }
  const KittiLabeler labeler(calib, params.labeling);
  std::vector<SemanticKittiObject> out;
  for (auto& [key, indices] : groups) {
    if (static_cast<int>(indices.size()) < params.min_points) continue;
    SemanticKittiObject o;
    o.semantic = key.first;
    o.instance = key.second;
    o.type = *semanticKittiObjectType(o.semantic);
    o.indices = std::move(indices);
    std::vector<Eigen::Vector3f> points;
    points.reserve(o.indices.size());
    Eigen::Vector2f lo(std::numeric_limits<float>::infinity(),
                       std::numeric_limits<float>::infinity());
    Eigen::Vector2f hi = -lo;
    float nearest = std::numeric_limits<float>::infinity();
    for (const auto i : o.indices) {
      points.push_back(cloud[i].getVector3fMap());
      lo = lo.cwiseMin(points.back().head<2>()), hi = hi.cwiseMax(points.back().head<2>());
      nearest = std::min(nearest, range[i]);
    }
    // Local ground: the scan's ground-class points around the instance's extent.
    std::vector<float> heights;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!isSemanticKittiGround(labels[i].semantic)) continue;
      const auto& p = cloud[i];
      if (p.x >= lo.x() - params.ground_radius && p.x <= hi.x() + params.ground_radius &&
          p.y >= lo.y() - params.ground_radius && p.y <= hi.y() + params.ground_radius)
        heights.push_back(p.z);
    }
    const std::optional<float> ground = groundHeight(heights, params.min_ground_points);
    o.box = fitInstanceBox(points, o.type, ground, params);

    // Angular footprint of the box: azimuths relative to its centre's, elevations.
    const Eigen::Matrix<float, 3, 8> corners = o.box.corners();
    const float reference = std::atan2(o.box.bottom_center.y(), o.box.bottom_center.x());
    float a0 = std::numeric_limits<float>::infinity(), a1 = -a0, e0 = a0, e1 = -a0;
    for (int k = 0; k < 8; ++k) {
      const float a = relativeAzimuth(corners(0, k), corners(1, k), reference);
      const float e = std::atan2(corners(2, k), std::hypot(corners(0, k), corners(1, k)));
      a0 = std::min(a0, a), a1 = std::max(a1, a), e0 = std::min(e0, e), e1 = std::max(e1, e);
    }
    std::size_t hiding = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (range[i] >= nearest - params.hide_tolerance || isSemanticKittiGround(labels[i].semantic))
        continue;
      if (elevation[i] < e0 || elevation[i] > e1) continue;
      const float a = wrapAngle(azimuth[i] - reference);
      if (a < a0 || a > a1) continue;
      if (labels[i].instance == o.instance && labels[i].semantic == o.semantic) continue;
      ++hiding;
    }
    o.visible_fraction =
        static_cast<float>(o.indices.size()) / static_cast<float>(o.indices.size() + hiding);
    o.occlusion = labeler.occlusionLevel(o.visible_fraction);
    const float span = e1 - e0;
    o.truncation = span > 0.0f ? std::min(1.0f, (std::max(0.0f, e1 - elevation_max) +
                                                 std::max(0.0f, elevation_min - e0)) /
                                                    span)
                               : 0.0f;

    // Label and difficulty: in the camera's view as it is, else as if turned straight ahead.
    float bbox_height = 0.0f, truncation = o.truncation;
    if (const auto label = labeler.boxToLabel(o.box, o.type)) {
      o.in_camera_view = true;
      o.label = *label;
      o.label.truncation = std::max(o.label.truncation, o.truncation);
      bbox_height = o.label.bboxHeight();
      truncation = o.label.truncation;
    } else {
      o.label = labelFromSensorBox(o.box, o.type, calib);
      o.label.truncation = o.truncation;
      OrientedBox ahead = o.box;
      const float c = std::cos(-reference), s = std::sin(-reference);
      const Eigen::Vector3f& p = o.box.bottom_center;
      ahead.bottom_center = Eigen::Vector3f(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
      ahead.yaw = wrapAngle(o.box.yaw - reference);
      if (const auto seen = labeler.boxToLabel(ahead, o.type)) bbox_height = seen->bboxHeight();
    }
    o.label.occlusion = o.occlusion;
    for (KittiDifficulty d : kKittiDifficulties)
      if (kittiWithinDifficulty(bbox_height, o.occlusion, truncation, d)) {
        o.difficulty = static_cast<int>(d);
        break;
      }
    out.push_back(std::move(o));
  }
  return out;
}

BankObject bankObjectOf(const SemanticKittiObject& object,
                        const pcl::PointCloud<pcl::PointXYZI>& cloud, const std::string& id) {
  BankObject b;
  b.type = object.type;
  b.difficulty = object.difficulty;
  b.box = object.box;
  b.label = object.label;
  b.source_id = id;
  b.points = pcl::PointCloud<pcl::PointXYZI>(cloud, object.indices);
  b.points.is_dense = true;
  return b;
}

int addSemanticKittiScans(ObjectBank& bank, const std::string& dir,
                          const std::vector<std::string>& ids, const KittiCalibration& calib,
                          const SemanticKittiObjectParameters& params) {
  int kept = 0;
  for (const std::string& id : selectSemanticKittiScans(dir, ids)) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    const auto labels = loadSemanticKittiScan(dir, id, cloud);
    for (const SemanticKittiObject& o : semanticKittiObjects(cloud, labels, calib, params))
      kept += bank.addObject(bankObjectOf(o, cloud, id)) ? 1 : 0;
  }
  return kept;
}

}  // namespace pcl_vote3deep
