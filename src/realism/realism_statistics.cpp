// RealismStatistics: real-vs-simulated frame statistics (see the header).
#include "pcl_vote3deep/realism/realism_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "pcl_vote3deep/common/number_text.h"
#include "pcl_vote3deep/common/order_statistics.h"

namespace pcl_vote3deep {

int RealismStatistics::pointsInBox(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                   const KittiObject& label, const KittiCalibration& calib,
                                   std::vector<float>* heights) const {
  // Corners 0-3: bottom face in cyclic order, 4-7 above them; corners 1, 3 and 4 are the
  // neighbours of corner 0, so the box is c0 + s*e1 + t*e2 + u*e3 with s, t, u in [0, 1].
  const Eigen::Matrix<double, 3, 8> c = calib.boxCornersVelodyne(label);
  const Eigen::Vector3d c0 = c.col(0);
  Eigen::Vector3d e1 = c.col(1) - c0, e2 = c.col(3) - c0, e3 = c.col(4) - c0;
  const double l1 = e1.norm(), l2 = e2.norm(), l3 = e3.norm();
  if (l1 <= 0 || l2 <= 0 || l3 <= 0) return 0;
  e1 /= l1;
  e2 /= l2;
  e3 /= l3;
  const double m = params_.box_margin;
  const Eigen::Vector3d centre = c0 + 0.5 * (c.col(1) - c0) + 0.5 * (c.col(3) - c0);
  const double reach = 0.5 * std::sqrt(l1 * l1 + l2 * l2) + m + 0.5;
  int n = 0;
  for (const auto& p : cloud) {
    const Eigen::Vector3d q(p.x, p.y, p.z);
    if (std::abs(q.x() - centre.x()) > reach || std::abs(q.y() - centre.y()) > reach) continue;
    const Eigen::Vector3d d = q - c0;
    const double s = d.dot(e1), t = d.dot(e2), u = d.dot(e3);
    if (s < -m || s > l1 + m || t < -m || t > l2 + m) continue;
    if (u < params_.bottom_clearance || u > l3 + m) continue;
    ++n;
    if (heights) heights->push_back(static_cast<float>(u / l3));
  }
  return n;
}

FrameStatistics RealismStatistics::compute(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                           const std::vector<KittiObject>& labels,
                                           const KittiCalibration& calib) const {
  FrameStatistics st;
  st.points = cloud.size();
  BackgroundGroundPlane ground(params_.ground);
  ground.compute(cloud);
  st.ground_points = ground.groundIndices(cloud).size();
  st.ground_fraction = st.points ? static_cast<double>(st.ground_points) / st.points : 0.0;

  const int bins = std::max(1, params_.reflectance_bins);
  st.reflectance_histogram.assign(bins, 0.0);
  double sum = 0;
  for (const auto& p : cloud) {
    const float r = std::clamp(p.intensity, 0.0f, 1.0f);
    st.reflectance_histogram[std::min(bins - 1, static_cast<int>(r * bins))] += 1.0;
    sum += r;
  }
  if (st.points) {
    for (double& h : st.reflectance_histogram) h /= static_cast<double>(st.points);
    st.mean_reflectance = sum / static_cast<double>(st.points);
  }

  st.objects = objectCounts(cloud, labels, calib);
  return st;
}

std::vector<ObjectPointCount> RealismStatistics::objectCounts(
    const pcl::PointCloud<pcl::PointXYZI>& cloud, const std::vector<KittiObject>& labels,
    const KittiCalibration& calib) const {
  std::vector<ObjectPointCount> out;
  for (const auto& label : labels) {
    if (label.type != params_.object_type) continue;
    if (label.occlusion > params_.object_max_occlusion) continue;
    if (label.truncation > params_.object_max_truncation) continue;
    const Eigen::Vector3d bottom = calib.rectToVelodyne(label.location.cast<double>());
    const float range = static_cast<float>(std::hypot(bottom.x(), bottom.y()));
    if (range < params_.object_min_range || range > params_.object_max_range) continue;
    ObjectPointCount oc;
    oc.type = label.type;
    oc.range = range;
    oc.occlusion = label.occlusion;
    oc.points = pointsInBox(cloud, label, calib);
    if (oc.points < params_.object_min_points) continue;
    out.push_back(oc);
  }
  return out;
}

std::vector<ObjectRangeRow> objectsByRange(const std::vector<ObjectPointCount>& objects,
                                           const std::vector<float>& edges) {
  if (edges.empty()) throw std::invalid_argument("objectsByRange: no range edge");
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (!(edges[i] > edges[i - 1]))
      throw std::invalid_argument("objectsByRange: range edges must ascend");
  std::vector<ObjectRangeRow> rows;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    ObjectRangeRow r;
    r.min_m = edges[i];
    r.max_m = i + 1 < edges.size() ? edges[i + 1] : std::numeric_limits<float>::infinity();
    std::vector<int> points;
    int occluded = 0;
    for (const ObjectPointCount& o : objects) {
      if (o.range < r.min_m || o.range >= r.max_m) continue;
      points.push_back(o.points);
      occluded += o.occlusion > 0;
    }
    r.objects = static_cast<int>(points.size());
    if (!points.empty()) {
      r.median_points = median(points);
      r.q1_points = nearestRankPercentile(points, 25.0);
      r.q3_points = nearestRankPercentile(points, 75.0);
      r.occluded_share = static_cast<double>(occluded) / r.objects;
    }
    rows.push_back(r);
  }
  return rows;
}

std::string objectsByRangeMarkdownTable(const std::vector<ObjectRangeRow>& rows) {
  std::ostringstream out;
  out << "| range | objects | returns, median [quartiles] | occluded |\n|---|---:|---|---:|\n";
  for (const ObjectRangeRow& r : rows) {
    out << "| " << numberText(r.min_m) << (std::isinf(r.max_m) ? "+" : "-" + numberText(r.max_m))
        << " m | " << r.objects << " | ";
    if (r.objects == 0) {
      out << "- | - |\n";
      continue;
    }
    char cell[96];
    std::snprintf(cell, sizeof(cell), "%g [%d, %d] | %.0f %% |\n", r.median_points, r.q1_points,
                  r.q3_points, 100.0 * r.occluded_share);
    out << cell;
  }
  return out.str();
}

RealismSummary RealismStatistics::summarize(const std::vector<FrameStatistics>& frames) const {
  RealismSummary s;
  s.frames = static_cast<int>(frames.size());
  s.reference_range = params_.reference_range;
  const int bins = std::max(1, params_.reflectance_bins);
  s.reflectance_histogram.assign(bins, 0.0);
  double points = 0, ground = 0, refl_sum = 0;
  double obj_points = 0, obj_norm = 0, obj_range = 0;
  for (const auto& f : frames) {
    points += static_cast<double>(f.points);
    ground += static_cast<double>(f.ground_points);
    refl_sum += f.mean_reflectance * static_cast<double>(f.points);
    for (int b = 0; b < bins && b < static_cast<int>(f.reflectance_histogram.size()); ++b)
      s.reflectance_histogram[b] += f.reflectance_histogram[b] * static_cast<double>(f.points);
    for (const auto& o : f.objects) {
      ++s.objects;
      obj_points += o.points;
      const double k = o.range / params_.reference_range;
      obj_norm += o.points * k * k;
      obj_range += o.range;
    }
  }
  if (s.frames > 0) s.points_per_frame = points / s.frames;
  if (points > 0) {
    s.ground_fraction = ground / points;
    s.mean_reflectance = refl_sum / points;
    for (double& h : s.reflectance_histogram) h /= points;
  }
  if (s.objects > 0) {
    s.points_per_object = obj_points / s.objects;
    s.points_per_object_normalised = obj_norm / s.objects;
    s.object_mean_range = obj_range / s.objects;
  }
  return s;
}

double histogramDistance(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::max(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = i < a.size() ? a[i] : 0.0, y = i < b.size() ? b[i] : 0.0;
    d += std::abs(x - y);
  }
  return 0.5 * d;
}

namespace {
RealismRow relativeRow(const std::string& name, double real, double sim, double tol) {
  RealismRow r;
  r.quantity = name;
  r.real = real;
  r.simulated = sim;
  r.difference = real != 0 ? std::abs(sim - real) / std::abs(real) : (sim == 0 ? 0.0 : 1e9);
  r.tolerance = tol;
  return r;
}
}  // namespace

std::vector<RealismRow> compareRealism(const RealismSummary& real, const RealismSummary& sim,
                                       double tolerance) {
  std::vector<RealismRow> rows;
  rows.push_back(
      relativeRow("points per frame", real.points_per_frame, sim.points_per_frame, tolerance));
  rows.push_back(
      relativeRow("ground-return fraction", real.ground_fraction, sim.ground_fraction, tolerance));
  rows.push_back(
      relativeRow("mean reflectance", real.mean_reflectance, sim.mean_reflectance, tolerance));
  RealismRow h;
  h.quantity = "reflectance histogram (total-variation distance)";
  h.real = 0.0;
  h.difference = h.simulated =
      histogramDistance(real.reflectance_histogram, sim.reflectance_histogram);
  h.tolerance = tolerance;
  rows.push_back(h);
  char name[96];
  std::snprintf(name, sizeof name, "points per object x (range / %.0f m)^2", real.reference_range);
  rows.push_back(relativeRow(name, real.points_per_object_normalised,
                             sim.points_per_object_normalised, tolerance));
  RealismRow raw = relativeRow("points per object in the range window (raw)",
                               real.points_per_object, sim.points_per_object, tolerance);
  raw.informational = true;
  rows.push_back(raw);
  return rows;
}

std::string realismMarkdownTable(const std::vector<RealismRow>& rows, const RealismSummary& real,
                                 const RealismSummary& sim, const std::string& sim_name) {
  std::ostringstream out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "| quantity | real (%d frames) | %s (%d frames) | difference | "
                "tolerance | within |\n",
                real.frames, sim_name.c_str(), sim.frames);
  out << buf << "|---|---:|---:|---:|---:|:---:|\n";
  for (const auto& r : rows) {
    const bool hist = r.quantity.find("histogram") != std::string::npos;
    if (hist)
      std::snprintf(buf, sizeof buf, "| %s | - | - | %.3f | %.2f | %s |\n", r.quantity.c_str(),
                    r.difference, r.tolerance, r.within() ? "yes" : "**no**");
    else
      std::snprintf(
          buf, sizeof buf, "| %s | %.4g | %.4g | %.1f%% | %s | %s |\n", r.quantity.c_str(), r.real,
          r.simulated, 100.0 * r.difference,
          r.informational
              ? "-"
              : (std::to_string(static_cast<int>(std::lround(100.0 * r.tolerance))) + "%").c_str(),
          r.informational ? "(info)" : (r.within() ? "yes" : "**no**"));
    out << buf;
  }
  std::snprintf(buf, sizeof buf,
                "| objects counted (mean range, m) | %d (%.1f) | %d (%.1f) | | | |\n", real.objects,
                real.object_mean_range, sim.objects, sim.object_mean_range);
  out << buf << "\nReflectance histogram (share of points per bin of width "
      << 1.0 / std::max<std::size_t>(1, real.reflectance_histogram.size()) << "):\n\n| bin |";
  for (std::size_t b = 0; b < real.reflectance_histogram.size(); ++b) {
    std::snprintf(buf, sizeof buf, " %.1f |",
                  static_cast<double>(b) / real.reflectance_histogram.size());
    out << buf;
  }
  out << "\n|---|";
  for (std::size_t b = 0; b < real.reflectance_histogram.size(); ++b) out << "---:|";
  out << "\n| real |";
  for (double v : real.reflectance_histogram) {
    std::snprintf(buf, sizeof buf, " %.3f |", v);
    out << buf;
  }
  out << "\n| " << sim_name << " |";
  for (double v : sim.reflectance_histogram) {
    std::snprintf(buf, sizeof buf, " %.3f |", v);
    out << buf;
  }
  out << "\n";
  return out.str();
}

}  // namespace pcl_vote3deep
