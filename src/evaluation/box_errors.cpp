// The box errors of matched detections (see box_errors.h).
#include "pcl_vote3deep/evaluation/box_errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

namespace {

/// The unit vector of the sensor's ray through the truth's ground-plane centre (sensor x where
/// the truth sits at the origin).
Eigen::Vector2d rayOf(const OrientedBox& truth) {
  const Eigen::Vector2d c = truth.bottom_center.head<2>().cast<double>();
  const double n = c.norm();
  return n > 1e-9 ? Eigen::Vector2d(c / n) : Eigen::Vector2d(1.0, 0.0);
}

double degrees(double rad) { return rad * 180.0 / kPi; }

/// An angle (rad) wrapped to [-period / 2, period / 2), in degrees.
double wrappedDegrees(double rad, double period) {
  return degrees(wrapAnglePositive(rad + 0.5 * period, period) - 0.5 * period);
}

}  // namespace

std::string boxComponentName(BoxComponent component) {
  switch (component) {
    case BoxComponent::kAlongRay:
      return "along ray";
    case BoxComponent::kAcrossRay:
      return "across ray";
    case BoxComponent::kLength:
      return "length";
    case BoxComponent::kWidth:
      return "width";
    case BoxComponent::kHeading:
      return "heading";
    case BoxComponent::kCentre:
      return "centre";
    case BoxComponent::kFootprintSize:
      return "length + width";
  }
  return "?";
}

OrientedBox withTruthComponent(const OrientedBox& detection, const OrientedBox& truth,
                               BoxComponent component) {
  OrientedBox out = detection;
  const Eigen::Vector2d u = rayOf(truth), v(-u.y(), u.x());
  const Eigen::Vector2d d = detection.bottom_center.head<2>().cast<double>();
  const Eigen::Vector2d t = truth.bottom_center.head<2>().cast<double>();
  Eigen::Vector2d c = d;
  switch (component) {
    case BoxComponent::kAlongRay:
      c = d + u * (t - d).dot(u);
      break;
    case BoxComponent::kAcrossRay:
      c = d + v * (t - d).dot(v);
      break;
    case BoxComponent::kCentre:
      c = t;
      break;
    case BoxComponent::kLength:
      out.length = truth.length;
      break;
    case BoxComponent::kWidth:
      out.width = truth.width;
      break;
    case BoxComponent::kFootprintSize:
      out.length = truth.length;
      out.width = truth.width;
      break;
    case BoxComponent::kHeading:
      out.yaw = truth.yaw;
      break;
  }
  out.bottom_center.x() = static_cast<float>(c.x());
  out.bottom_center.y() = static_cast<float>(c.y());
  return out;
}

BoxError boxErrorOf(const OrientedBox& truth, const OrientedBox& detection) {
  BoxError e;
  const Eigen::Vector2d u = rayOf(truth), v(-u.y(), u.x());
  const Eigen::Vector2d delta = (detection.bottom_center.head<2>().cast<double>() -
                                 truth.bottom_center.head<2>().cast<double>());
  e.range = truth.bottom_center.head<2>().cast<double>().norm();
  e.bev_iou = bevOverlap(detection, truth);
  e.iou_3d = overlap3d(detection, truth);
  e.along_ray = delta.dot(u);
  e.across_ray = delta.dot(v);
  e.length = static_cast<double>(detection.length) - truth.length;
  e.width = static_cast<double>(detection.width) - truth.width;
  e.height = static_cast<double>(detection.height) - truth.height;
  e.bottom = static_cast<double>(detection.bottom_center.z()) - truth.bottom_center.z();
  const double dyaw = static_cast<double>(detection.yaw) - truth.yaw;
  e.heading_180 = wrappedDegrees(dyaw, kPi);
  e.heading_360 = wrappedDegrees(dyaw, kTwoPi);
  for (std::size_t k = 0; k < kBoxComponentCount; ++k)
    e.bev_iou_with[k] = bevOverlap(withTruthComponent(detection, truth, kBoxComponents[k]), truth);
  return e;
}

std::vector<BoxError> matchBoxErrors(const std::vector<BevFrame>& frames,
                                     const BoxErrorParameters& params) {
  if (!(params.min_overlap > 0.0 && params.min_overlap <= 1.0))
    throw std::invalid_argument("matchBoxErrors: min_overlap must lie in (0, 1]");
  if (!(params.max_centre_distance >= 0.0) || !std::isfinite(params.max_centre_distance))
    throw std::invalid_argument("matchBoxErrors: max_centre_distance must be finite and >= 0");
  std::vector<BoxError> out;
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const BevFrame& f = frames[fi];
    const std::vector<std::size_t> order = rankedDetections(f, params.type, params.threshold);
    std::vector<char> taken(f.truths.size(), 0);
    for (const std::size_t i : order) {
      const OrientedBox& d = f.detections[i].box;
      int by_overlap = -1, by_distance = -1;
      double best_overlap = -1.0, best_distance = std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < f.truths.size(); ++t) {
        if (f.truths[t].type != params.type || taken[t]) continue;
        const OrientedBox& g = f.truths[t].box;
        const double o = bevOverlap(d, g);
        if (o >= params.min_overlap && o > best_overlap)
          by_overlap = static_cast<int>(t), best_overlap = o;
        const double dist =
            (d.bottom_center.head<2>().cast<double>() - g.bottom_center.head<2>().cast<double>())
                .norm();
        if (dist <= params.max_centre_distance && dist < best_distance)
          by_distance = static_cast<int>(t), best_distance = dist;
      }
      const int t = by_overlap >= 0 ? by_overlap : by_distance;
      if (t < 0) continue;
      const std::size_t ti = static_cast<std::size_t>(t);
      taken[ti] = 1;
      BoxError e = boxErrorOf(f.truths[ti].box, d);
      e.frame = fi;
      e.truth = ti;
      e.detection = i;
      e.counted = f.truths[ti].counted;
      e.score = f.detections[i].score;
      out.push_back(e);
    }
  }
  return out;
}

ErrorQuantiles errorQuantiles(std::vector<double> values) {
  ErrorQuantiles q;
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  q.q10 = interpolatedQuantile(values, 0.1);
  q.q50 = interpolatedQuantile(values, 0.5);
  q.q90 = interpolatedQuantile(values, 0.9);
  double sum = 0.0;
  for (const double v : values) sum += std::abs(v);
  q.mean_abs = sum / static_cast<double>(values.size());
  return q;
}

std::vector<BoxErrorSummary> summariseBoxErrors(const std::vector<BevFrame>& frames,
                                                const std::vector<BoxError>& errors,
                                                const std::string& type,
                                                const std::vector<KittiRangeBin>& bins,
                                                double target) {
  if (bins.empty()) throw std::invalid_argument("summariseBoxErrors: no range bins");
  if (!(target > 0.0 && target <= 1.0))
    throw std::invalid_argument("summariseBoxErrors: the target overlap must lie in (0, 1]");
  std::vector<KittiRangeBin> all = bins;
  all.push_back(KittiRangeBin{});
  std::vector<BoxErrorSummary> out;
  for (const KittiRangeBin& bin : all) {
    BoxErrorSummary s;
    s.bin = bin;
    for (const BevFrame& f : frames)
      for (const BevTruth& t : f.truths)
        if (t.type == type && t.counted && bin.contains(t.box.bottom_center.head<2>().norm()))
          ++s.truths;
    std::vector<double> iou, along, across, length, width, height, bottom, h180, abs_h180;
    for (const BoxError& e : errors) {
      if (!e.counted || !bin.contains(e.range)) continue;
      ++s.matched;
      if (std::abs(e.heading_360) > 90.0) ++s.half_turned;
      iou.push_back(e.bev_iou);
      along.push_back(e.along_ray);
      across.push_back(e.across_ray);
      length.push_back(e.length);
      width.push_back(e.width);
      height.push_back(e.height);
      bottom.push_back(e.bottom);
      h180.push_back(e.heading_180);
      abs_h180.push_back(std::abs(e.heading_180));
      if (e.bev_iou >= target) continue;
      ++s.below_target;
      bool any = false;
      for (std::size_t k = 0; k < kBoxComponentCount; ++k)
        if (e.bev_iou_with[k] >= target) ++s.lifted[k], any = true;
      if (!any) ++s.lifted_by_none;
    }
    s.bev_iou = errorQuantiles(iou);
    s.along_ray = errorQuantiles(along);
    s.across_ray = errorQuantiles(across);
    s.length = errorQuantiles(length);
    s.width = errorQuantiles(width);
    s.height = errorQuantiles(height);
    s.bottom = errorQuantiles(bottom);
    s.heading_180 = errorQuantiles(h180);
    s.abs_heading_180 = errorQuantiles(abs_h180);
    out.push_back(s);
  }
  return out;
}

namespace {

std::string binName(const KittiRangeBin& b) {
  return b.min_m == 0.0 && std::isinf(b.max_m) ? std::string("all") : b.key() + " m";
}

std::string quantileCell(const ErrorQuantiles& q, int n, const char* format) {
  if (n == 0) return "–";
  char a[32], b[32], c[32];
  std::snprintf(a, sizeof(a), format, q.q10);
  std::snprintf(b, sizeof(b), format, q.q50);
  std::snprintf(c, sizeof(c), format, q.q90);
  return std::string(a) + " / " + b + " / " + c;
}

}  // namespace

std::string boxErrorTables(const std::vector<BoxErrorSummary>& summaries, double target) {
  std::ostringstream os;
  os << "| range | truths | matched | BEV IoU | along ray (m) | across ray (m) | length (m) | "
        "width (m) | height (m) | bottom (m) | heading mod 180 (deg) | abs heading mod 180 | "
        "turned > 90 deg |\n|---|---:|---:|---|---|---|---|---|---|---|---|---|---:|\n";
  for (const BoxErrorSummary& s : summaries)
    os << "| " << binName(s.bin) << " | " << s.truths << " | " << s.matched << " | "
       << quantileCell(s.bev_iou, s.matched, "%.2f") << " | "
       << quantileCell(s.along_ray, s.matched, "%+.2f") << " | "
       << quantileCell(s.across_ray, s.matched, "%+.2f") << " | "
       << quantileCell(s.length, s.matched, "%+.2f") << " | "
       << quantileCell(s.width, s.matched, "%+.2f") << " | "
       << quantileCell(s.height, s.matched, "%+.2f") << " | "
       << quantileCell(s.bottom, s.matched, "%+.2f") << " | "
       << quantileCell(s.heading_180, s.matched, "%+.1f") << " | "
       << quantileCell(s.abs_heading_180, s.matched, "%.1f") << " | " << s.half_turned << " |\n";
  char t[32];
  std::snprintf(t, sizeof(t), "%g", target);
  os << "\n| range | matched | BEV IoU < " << t << " |";
  for (const BoxComponent c : kBoxComponents) os << " " << boxComponentName(c) << " |";
  os << " none alone |\n|---|---:|---:|";
  for (std::size_t k = 0; k <= kBoxComponentCount; ++k) os << "---:|";
  os << "\n";
  for (const BoxErrorSummary& s : summaries) {
    os << "| " << binName(s.bin) << " | " << s.matched << " | " << s.below_target << " |";
    for (const int n : s.lifted) os << " " << n << " |";
    os << " " << s.lifted_by_none << " |\n";
  }
  return os.str();
}

std::string boxErrorList(const std::vector<BoxError>& errors,
                         const std::vector<std::string>& frame_names) {
  std::ostringstream os;
  os << "| frame | truth | score | range (m) | BEV IoU | 3D IoU | along | across | length | width "
        "| "
        "height | heading mod 360 (deg) | BEV IoU with the truth's:";
  for (const BoxComponent c : kBoxComponents) os << " " << boxComponentName(c) << " /";
  os << " |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const BoxError& e : errors) {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "| %s | %zu%s | %.2f | %.1f | %.2f | %.2f | %+.2f | %+.2f | %+.2f | %+.2f | "
                  "%+.2f | %+.0f |",
                  e.frame < frame_names.size() ? frame_names[e.frame].c_str() : "?", e.truth,
                  e.counted ? "" : " (ignored)", e.score, e.range, e.bev_iou, e.iou_3d, e.along_ray,
                  e.across_ray, e.length, e.width, e.height, e.heading_360);
    os << buf;
    for (std::size_t k = 0; k < kBoxComponentCount; ++k) {
      std::snprintf(buf, sizeof(buf), "%s%.2f", k == 0 ? " " : " / ", e.bev_iou_with[k]);
      os << buf;
    }
    os << " |\n";
  }
  return os.str();
}

}  // namespace pcl_vote3deep
