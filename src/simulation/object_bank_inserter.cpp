// Real objects of an object bank inserted into scans (see object_bank_inserter.h).
#include "pcl_vote3deep/simulation/object_bank_inserter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

namespace {

/// A range image of the sensor: per cell (azimuth x elevation) the nearest range of a set of
/// points.
class RangeImage {
 public:
  static constexpr std::int64_t kAzimuthStride = 100000;  // cell key: azimuth * stride + elevation

  RangeImage(float azimuth_cell_deg, float elevation_cell_deg)
      : az_(azimuth_cell_deg * static_cast<float>(kPi) / 180.0f),
        el_(elevation_cell_deg * static_cast<float>(kPi) / 180.0f) {}

  std::int64_t cell(const Eigen::Vector3f& p) const {
    const float horizontal = std::hypot(p.x(), p.y());
    const auto a = static_cast<std::int64_t>(std::floor(std::atan2(p.y(), p.x()) / az_));
    const auto e = static_cast<std::int64_t>(std::floor(std::atan2(p.z(), horizontal) / el_));
    return a * kAzimuthStride + e;
  }
  /// Adds p to its cell and to the cells beside it in azimuth.
  void add(const Eigen::Vector3f& p) {
    const float r = p.norm();
    const std::int64_t c = cell(p);
    for (std::int64_t d = -1; d <= 1; ++d) {
      auto [it, inserted] = nearest_.emplace(c + d * kAzimuthStride, r);
      if (!inserted) it->second = std::min(it->second, r);
    }
  }
  /// Whether something of the image lies in front of p (nearer by more than tolerance).
  bool hides(const Eigen::Vector3f& p, float tolerance) const {
    const auto it = nearest_.find(cell(p));
    return it != nearest_.end() && it->second < p.norm() - tolerance;
  }

 private:
  float az_, el_;
  std::unordered_map<std::int64_t, float> nearest_;
};

/// The range image of points, every point covering its cell and the cells beside it in azimuth:
/// the scan's azimuth steps and an object turned to a new azimuth do not fall on the same cell
/// boundaries, and without the spread the empty cells between points would let returns behind
/// an object (or an object behind an occluder) through.
RangeImage imageOf(const pcl::PointCloud<pcl::PointXYZI>& points,
                   const BankInsertionParameters& p) {
  RangeImage image(p.azimuth_cell_deg, p.elevation_cell_deg);
  for (const auto& q : points) image.add(q.getVector3fMap());
  return image;
}

/// The labels' sensor-frame boxes (labels with a 3D box).
std::vector<OrientedBox> labelledBoxes(const std::vector<KittiObject>& labels,
                                       const KittiCalibration& calib) {
  std::vector<OrientedBox> out;
  for (const KittiObject& l : labels)
    if (!l.isDontCare() && l.length > 0.0f && std::abs(l.location.z()) < 500.0f)
      out.push_back(sensorBoxFromLabel(l, calib));
  return out;
}

}  // namespace

ObjectBankInserter::ObjectBankInserter(const ObjectBank& bank,
                                       const BankInsertionParameters& params,
                                       const LabelingParameters& labeling)
    : bank_(bank), params_(params), labeling_(labeling) {}

BankInsertion ObjectBankInserter::insert(const pcl::PointCloud<pcl::PointXYZI>& scan,
                                         const std::vector<KittiObject>& labels,
                                         const KittiCalibration& calib,
                                         const std::vector<BankObject>& placed) const {
  BankInsertion out;
  out.labels = labels;
  const float tol = params_.occlusion_tolerance;
  const float clearance = bank_.getParameters().ground_clearance;
  const float margin = bank_.getParameters().margin;

  // Scan points inside an inserted box (above its ground) are gone: the object stands there.
  std::vector<char> removed(scan.size(), 0);
  for (std::size_t i = 0; i < scan.size(); ++i)
    for (const BankObject& o : placed)
      if (scan[i].z > o.box.bottom_center.z() + clearance &&
          o.box.contains(scan[i].getVector3fMap(), margin))
        removed[i] = 1;
  pcl::PointCloud<pcl::PointXYZI> kept_scan;
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (!removed[i]) kept_scan.push_back(scan[i]);
  const RangeImage scan_image = imageOf(kept_scan, params_);

  // Inserted points behind the scan's returns or another inserted object are hidden.
  std::vector<RangeImage> object_images;
  object_images.reserve(placed.size());
  for (const BankObject& o : placed) object_images.push_back(imageOf(o.points, params_));
  for (std::size_t k = 0; k < placed.size(); ++k) {
    BankObject visible = placed[k];
    visible.points.clear();
    for (const auto& p : placed[k].points) {
      const Eigen::Vector3f v = p.getVector3fMap();
      bool hidden = scan_image.hides(v, tol);
      for (std::size_t j = 0; j < placed.size() && !hidden; ++j)
        hidden = j != k && object_images[j].hides(v, tol);
      if (hidden)
        ++out.removed_object_points;
      else
        visible.points.push_back(p);
    }
    visible.points.width = static_cast<std::uint32_t>(visible.points.size());
    visible.points.height = 1;
    out.inserted.push_back(std::move(visible));
  }

  // Scan returns behind a visible inserted point are hidden by the object.
  std::vector<RangeImage> visible_images;
  for (const BankObject& o : out.inserted) visible_images.push_back(imageOf(o.points, params_));
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!removed[i])
      for (const RangeImage& image : visible_images)
        if (image.hides(scan[i].getVector3fMap(), tol)) {
          removed[i] = 1;
          break;
        }
    if (removed[i]) {
      ++out.removed_scan_points;
      continue;
    }
    out.cloud.push_back(scan[i]);
    out.point_source.push_back(-1);
  }
  for (std::size_t k = 0; k < out.inserted.size(); ++k)
    for (const auto& p : out.inserted[k].points) {
      out.cloud.push_back(p);
      out.point_source.push_back(static_cast<int>(k));
    }
  out.cloud.width = static_cast<std::uint32_t>(out.cloud.size());
  out.cloud.height = 1;
  out.cloud.is_dense = true;

  // Labels: the real label's class and size at the new place; occlusion no lower than the real
  // one, from the share of the object's points still visible.
  const KittiLabeler labeler(calib, labeling_);
  for (std::size_t k = 0; k < out.inserted.size(); ++k) {
    const BankObject& o = out.inserted[k];
    auto label = labeler.boxToLabel(o.box, o.type);
    if (!label) continue;  // outside the camera's view: KITTI labels nothing there
    const std::size_t before = placed[k].points.size();
    if (static_cast<int>(o.points.size()) < labeling_.min_points) {
      out.labels.push_back(KittiLabeler::dontCare(label->bbox.cast<double>()));
      continue;
    }
    const float share = before > 0 ? static_cast<float>(o.points.size()) / before : 0.0f;
    label->occlusion = std::max(std::min(o.label.occlusion, 2), labeler.occlusionLevel(share));
    out.labels.push_back(*label);
  }
  std::stable_partition(out.labels.begin(), out.labels.end(),
                        [](const KittiObject& l) { return !l.isDontCare(); });
  return out;
}

BankInsertion ObjectBankInserter::generate(const pcl::PointCloud<pcl::PointXYZI>& scan,
                                           const std::vector<KittiObject>& labels,
                                           const KittiCalibration& calib, std::uint64_t seed,
                                           int frame) const {
  BackgroundGroundPlane ground;
  const bool found = !bank_.empty() && ground.compute(scan);
  std::vector<BankObject> placed;
  if (found) {
    BackgroundFreeSpace free_space(scan, ground, params_.free_space);
    // Labelled real objects: reserved, and their points must stay (mostly) visible.
    const std::vector<OrientedBox> boxes = labelledBoxes(labels, calib);
    std::vector<pcl::PointCloud<pcl::PointXYZI>> label_points(boxes.size());
    for (std::size_t l = 0; l < boxes.size(); ++l) {
      free_space.reserve(boxes[l]);
      for (const auto& p : scan)
        if (boxes[l].contains(p.getVector3fMap(), 0.1f)) label_points[l].push_back(p);
    }
    const RangeImage scan_image = imageOf(scan, params_);
    const KittiLabeler labeler(calib, labeling_);

    // The bank's objects by class, for class-balanced draws.
    std::map<std::string, std::vector<std::size_t>> by_type;
    for (std::size_t i = 0; i < bank_.size(); ++i)
      by_type[params_.balance_classes ? bank_.objects()[i].type : ""].push_back(i);
    std::vector<const std::vector<std::size_t>*> types;
    for (const auto& [type, ids] : by_type) types.push_back(&ids);

    SimRandom rng(seed, static_cast<std::uint64_t>(frame), 0x42414E4Bull /* "BANK" */);
    const int wanted = rng.uniformInt(params_.min_objects, params_.max_objects);
    const float max_az = params_.max_abs_azimuth_deg * static_cast<float>(kPi) / 180.0f;
    for (int n = 0; n < wanted; ++n) {
      const auto& ids =
          *types[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(types.size()) - 1))];
      const BankObject& source = bank_.objects()[ids[static_cast<std::size_t>(
          rng.uniformInt(0, static_cast<int>(ids.size()) - 1))]];
      for (int attempt = 0; attempt < params_.attempts_per_object; ++attempt) {
        const bool mirror = rng.bernoulli(params_.mirror_probability);
        const float az = static_cast<float>(rng.uniform(-max_az, max_az));
        const Eigen::Vector3f& b = source.box.bottom_center;
        const float source_az = std::atan2(mirror ? -b.y() : b.y(), b.x());
        const float angle = wrapAngle(az - source_az);
        const float c = std::cos(angle), s = std::sin(angle);
        const float y0 = mirror ? -b.y() : b.y();
        const float x = c * b.x() - s * y0, y = s * b.x() + c * y0;
        const float dz = ground.localHeight(x, y) - b.z();
        BankObject candidate = placedBankObject(source, angle, mirror, dz);
        if (!labeler.boxToLabel(candidate.box, candidate.type)) continue;  // out of view
        // Free space: seen ground, no return inside, no labelled or inserted box overlapped.
        if (!free_space.isFree(candidate.box)) continue;
        // Enough of it must stay visible, and it must not hide labelled real objects.
        int visible = 0;
        for (const auto& p : candidate.points)
          visible += !scan_image.hides(p.getVector3fMap(), params_.occlusion_tolerance);
        if (visible < params_.min_visible_points) continue;
        const RangeImage image = imageOf(candidate.points, params_);
        bool hides_label = false;
        for (const auto& points : label_points) {
          std::size_t hidden = 0;
          for (const auto& p : points)
            hidden += image.hides(p.getVector3fMap(), params_.occlusion_tolerance);
          hides_label = hides_label || (!points.empty() &&
                                        hidden > params_.max_hidden_label_fraction * points.size());
        }
        if (hides_label) continue;
        free_space.reserve(candidate.box);
        placed.push_back(std::move(candidate));
        break;
      }
    }
  }
  BankInsertion out = insert(scan, labels, calib, placed);
  out.ground_found = found;
  return out;
}

}  // namespace pcl_vote3deep
