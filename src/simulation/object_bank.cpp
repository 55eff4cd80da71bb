// The object bank of real labelled objects (see object_bank.h).
#include "pcl_vote3deep/simulation/object_bank.h"

#include <strings.h>

#include <algorithm>
#include <cmath>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_benchmark.h"
#include "pcl_vote3deep/kitti/kitti_box.h"

namespace pcl_vote3deep {

namespace {

int difficultyOf(const KittiObject& label) {
  for (KittiDifficulty d : kKittiDifficulties)
    if (kittiWithinDifficulty(label.bboxHeight(), label.occlusion, label.truncation, d))
      return static_cast<int>(d);
  return -1;
}

}  // namespace

pcl::PointCloud<pcl::PointXYZI> ObjectBank::pointsInBox(
    const pcl::PointCloud<pcl::PointXYZI>& cloud, const OrientedBox& box) const {
  pcl::PointCloud<pcl::PointXYZI> out;
  const float floor = box.bottom_center.z() + params_.ground_clearance;
  for (const auto& p : cloud)
    if (p.z > floor && box.contains(p.getVector3fMap(), params_.margin)) out.push_back(p);
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

int ObjectBank::addFrame(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                         const std::vector<KittiObject>& labels, const KittiCalibration& calib,
                         const std::string& id) {
  int kept = 0;
  for (const KittiObject& label : labels) {
    const bool wanted = std::any_of(
        params_.types.begin(), params_.types.end(),
        [&label](const std::string& t) { return strcasecmp(t.c_str(), label.type.c_str()) == 0; });
    if (!wanted || label.length <= 0.0f || label.width <= 0.0f || label.height <= 0.0f) continue;
    BankObject o;
    o.type = label.type;
    o.label = label;
    o.difficulty = difficultyOf(label);
    o.box = sensorBoxFromLabel(label, calib);
    o.source_id = id;
    o.points = pointsInBox(cloud, o.box);
    if (static_cast<int>(o.points.size()) < params_.min_points) continue;
    objects_.push_back(std::move(o));
    ++kept;
  }
  return kept;
}

bool ObjectBank::addObject(BankObject object) {
  const bool wanted = std::any_of(
      params_.types.begin(), params_.types.end(),
      [&object](const std::string& t) { return strcasecmp(t.c_str(), object.type.c_str()) == 0; });
  if (!wanted || static_cast<int>(object.points.size()) < params_.min_points) return false;
  objects_.push_back(std::move(object));
  return true;
}

int ObjectBank::addFrames(const FrameSource& source) {
  int kept = 0;
  for (const std::string& id : source.ids()) {
    const auto labels = source.loadLabels(id);
    const auto calib = source.loadCalibration(id);
    if (!labels || !calib) continue;
    pcl::PointCloud<pcl::PointXYZI> cloud;
    source.loadCloud(id, cloud);
    kept += addFrame(cloud, *labels, *calib, id);
  }
  return kept;
}

BankObject placedBankObject(const BankObject& object, float angle, bool mirror, float dz) {
  BankObject out = object;
  const float c = std::cos(angle), s = std::sin(angle);
  auto move = [&](const Eigen::Vector3f& p) {
    const float y = mirror ? -p.y() : p.y();
    return Eigen::Vector3f(c * p.x() - s * y, s * p.x() + c * y, p.z() + dz);
  };
  out.box.bottom_center = move(object.box.bottom_center);
  out.box.yaw = wrapAngle((mirror ? -object.box.yaw : object.box.yaw) + angle);
  for (auto& p : out.points) p.getVector3fMap() = move(p.getVector3fMap());
  return out;
}

}  // namespace pcl_vote3deep
