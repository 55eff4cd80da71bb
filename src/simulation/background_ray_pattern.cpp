// BackgroundRayPattern: laser rings and rays of a real scan (see the header).
#include "pcl_vote3deep/simulation/background_ray_pattern.h"

#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/geometry/angle.h"

namespace pcl_vote3deep {

namespace {

float azimuthOf(const pcl::PointXYZI& p) { return std::atan2(p.y, p.x); }
float elevationOf(const pcl::PointXYZI& p) {
  return std::atan2(p.z, std::sqrt(p.x * p.x + p.y * p.y));
}
float rangeOf(const pcl::PointXYZI& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

/// Elevation of a ring as a function of azimuth: e0 + a cos(az) + b sin(az).  The recording
/// car's pitch and roll tilt every ring this way (on KITTI's frames by up to ~0.2 deg).
struct ElevationProfile {
  float e0 = 0, a = 0, b = 0;
  float at(float az) const { return e0 + a * std::cos(az) + b * std::sin(az); }
};

ElevationProfile fitProfile(const std::vector<float>& az, const std::vector<float>& el,
                            float fallback) {
  ElevationProfile prof;
  prof.e0 = fallback;
  if (az.size() < 20) return prof;
  std::vector<char> use(az.size(), 1);
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < az.size(); ++i) {
      if (!use[i]) continue;
      const Eigen::Vector3d row(1.0, std::cos(az[i]), std::sin(az[i]));
      AtA += row * row.transpose();
      Atb += row * el[i];
      ++n;
    }
    if (n < 20) break;
    // Keep the tilt terms small unless the data supports them (ridge on a and b).
    AtA(1, 1) += 1e-3 * n;
    AtA(2, 2) += 1e-3 * n;
    const Eigen::Vector3d x = AtA.ldlt().solve(Atb);
    prof.e0 = static_cast<float>(x[0]);
    prof.a = static_cast<float>(x[1]);
    prof.b = static_cast<float>(x[2]);
    // Reject outliers (points of a neighbouring laser, near returns) beyond 0.25 deg.
    const float tol = 0.25f * kPiF / 180.0f;
    for (std::size_t i = 0; i < az.size(); ++i) use[i] = std::abs(el[i] - prof.at(az[i])) < tol;
  }
  return prof;
}

}  // namespace

Eigen::Vector3f BackgroundRayPattern::direction(float elevation, float azimuth) {
  const float ce = std::cos(elevation);
  return Eigen::Vector3f(ce * std::cos(azimuth), ce * std::sin(azimuth), std::sin(elevation));
}

void BackgroundRayPattern::splitOrdered(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                        std::vector<int>& ring) const {
  // KITTI .bin: the lasers one after the other, each one turn of increasing azimuth starting at
  // the same azimuth (forward).  A new ring begins when the azimuth passes the scan's start
  // azimuth again (1.5 firings early, for jitter) after at least half a turn, or when it jumps
  // back by more than 5 deg (scans cropped to the camera view: each laser covers only part of
  // the turn).
  ring.assign(cloud.size(), -1);
  const double step = params_.default_azimuth_step;
  const double jump_back = -5.0 * kPi / 180.0;
  bool first = true;
  double scan_start = 0, prev = 0, prev_rel = 0, swept = 0;
  int current = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || rangeOf(p) < params_.min_range) continue;
    const double az = azimuthOf(p);
    if (first) {
      scan_start = az;
      prev = az;
      prev_rel = wrapAngle(az - scan_start + 1.5 * step);
      first = false;
      ring[i] = 0;
      continue;
    }
    const double d = wrapAngle(az - prev);
    const double rel = wrapAngle(az - scan_start + 1.5 * step);
    prev = az;
    if (d < jump_back) {
      ++current;
      swept = 0;
    } else {
      swept += d;
      if (prev_rel < 0 && rel >= 0 && swept > kPi) {
        ++current;
        swept = 0;
      }
    }
    prev_rel = rel;
    ring[i] = current;
  }
}

void BackgroundRayPattern::splitByElevation(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                            std::vector<int>& ring) const {
  std::vector<float> centres = params_.ring_elevations;
  if (centres.empty()) {
    // Histogram of far-field elevations (0.05 deg bins), peaks at least 0.25 deg apart.
    const float bin = 0.05f * kPiF / 180.0f;
    std::map<int, int> hist;
    for (const auto& p : cloud)
      if (std::isfinite(p.x) && rangeOf(p) > 15.0f)
        ++hist[static_cast<int>(std::floor(elevationOf(p) / bin))];
    std::vector<std::pair<int, int>> peaks;  // (count, bin)
    for (const auto& [b, c] : hist) {
      int smooth = 0;
      for (int k = -1; k <= 1; ++k) {
        auto it = hist.find(b + k);
        if (it != hist.end()) smooth += it->second;
      }
      peaks.push_back({smooth, b});
    }
    std::sort(peaks.rbegin(), peaks.rend());
    const int sep = 5;  // bins
    for (const auto& [c, b] : peaks) {
      if (c < 30 || static_cast<int>(centres.size()) >= params_.max_rings) break;
      bool near = false;
      for (float e : centres)
        if (std::abs(e / bin - (b + 0.5f)) < sep) near = true;
      if (!near) centres.push_back((b + 0.5f) * bin);
    }
  }
  std::sort(centres.rbegin(), centres.rend());  // ring 0 = highest
  ring.assign(cloud.size(), -1);
  if (centres.empty()) return;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || rangeOf(p) < params_.min_range) continue;
    const float e = elevationOf(p);
    int best = 0;
    for (std::size_t k = 1; k < centres.size(); ++k)
      if (std::abs(centres[k] - e) < std::abs(centres[best] - e)) best = static_cast<int>(k);
    ring[i] = best;
  }
}

void BackgroundRayPattern::compute(const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  rings_.clear();
  rays_.clear();
  point_ring_.clear();
  num_return_rays_ = 0;

  std::vector<int> ring;
  ordered_ = false;
  if (cloud.height > 1 && cloud.width > 1) {
    // Organized cloud: one row per laser.
    ring.assign(cloud.size(), -1);
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (std::isfinite(cloud[i].x) && rangeOf(cloud[i]) >= params_.min_range)
        ring[i] = static_cast<int>(i / cloud.width);
    ordered_ = true;
  } else {
    splitOrdered(cloud, ring);
    int n_rings = 0;
    for (int r : ring) n_rings = std::max(n_rings, r + 1);
    if (n_rings >= params_.min_ordered_rings && n_rings <= params_.max_rings) {
      ordered_ = true;
    } else {
      splitByElevation(cloud, ring);
    }
  }
  int n_rings = 0;
  for (int r : ring) n_rings = std::max(n_rings, r + 1);
  point_ring_ = ring;

  // Azimuth coverage of the scan (5 deg bins with any return): no-return rays are recovered
  // only inside the recorded field of view (a scan cropped to the camera view has none behind).
  constexpr int kCoverBins = 72;
  std::vector<char> covered(kCoverBins, 0);
  auto coverBin = [](float az) {
    const int b = static_cast<int>(std::floor((az + kPiF) / kTwoPiF * kCoverBins));
    return std::clamp(b, 0, kCoverBins - 1);
  };
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ring[i] >= 0) covered[coverBin(azimuthOf(cloud[i]))] = 1;

  // Per ring: returns sorted by azimuth.
  std::vector<std::vector<int>> members(n_rings);
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ring[i] >= 0) members[ring[i]].push_back(static_cast<int>(i));

  // Return rays first.
  rays_.reserve(cloud.size() + cloud.size() / 4);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (ring[i] < 0) continue;
    const auto& p = cloud[i];
    ScanRay ray;
    ray.range = rangeOf(p);
    ray.direction = Eigen::Vector3f(p.x, p.y, p.z) / ray.range;
    ray.point_index = static_cast<int>(i);
    ray.ring = ring[i];
    rays_.push_back(ray);
  }
  num_return_rays_ = rays_.size();

  rings_.resize(n_rings);
  for (int r = 0; r < n_rings; ++r) {
    auto& m = members[r];
    LaserRing& info = rings_[r];
    info.returns = static_cast<int>(m.size());
    std::vector<std::pair<float, int>> by_az;
    by_az.reserve(m.size());
    std::vector<float> far_az, far_el, all_el;
    for (int i : m) {
      const float az = azimuthOf(cloud[i]);
      by_az.push_back({az, i});
      const float el = elevationOf(cloud[i]);
      all_el.push_back(el);
      if (rangeOf(cloud[i]) > 10.0f) {
        far_az.push_back(az);
        far_el.push_back(el);
      }
    }
    std::sort(by_az.begin(), by_az.end());
    const float fallback = far_el.size() >= 20 ? medianElement(far_el) : medianElement(all_el);
    info.elevation = fallback;
    const ElevationProfile prof = fitProfile(far_az, far_el, fallback);
    info.elevation = prof.e0;

    std::vector<float> gaps;
    for (std::size_t k = 1; k < by_az.size(); ++k)
      gaps.push_back(by_az[k].first - by_az[k - 1].first);
    // Azimuth step: the mean spacing of neighbouring firings (gaps within 0.5-1.5 times the
    // median; the apparent azimuth of a return jitters with its range because each laser sits
    // a little off the sensor axis, so the median alone overestimates the step).
    float step = params_.default_azimuth_step;
    if (gaps.size() >= 50) {
      const float g = medianElement(gaps);
      double sum = 0;
      int n = 0;
      for (float x : gaps)
        if (x > 0.5f * g && x < 1.5f * g) {
          sum += x;
          ++n;
        }
      const float mean = n > 0 ? static_cast<float>(sum / n) : g;
      if (mean > 0.2f * step && mean < 5.0f * step) step = mean;
    }
    info.azimuth_step = step;
    info.slots = static_cast<int>(std::lround(kTwoPiF / step));
    info.azimuth_phase = by_az.empty() ? 0.0f : std::fmod(by_az.front().first + kTwoPiF, step);
    if (by_az.size() < static_cast<std::size_t>(params_.min_ring_coverage * info.slots)) continue;

    // No-return rays: every gap of more than gap_factor steps between neighbouring returns (the
    // turn closes over +-pi) holds round(gap / step) - 1 missing firings.  A short gap (at most
    // short_gap_firings missing) is a dropout on the surface its neighbours hit: its rays carry
    // the nearer neighbour's range, so only an object in front of that surface can catch them.
    // Longer gaps (sky, glass, absorbing or out-of-range surfaces) are open: range +infinity.
    for (std::size_t k = 0; k < by_az.size(); ++k) {
      const float a0 = by_az[k].first;
      const std::size_t k1 = k + 1 < by_az.size() ? k + 1 : 0;
      const float a1 = k + 1 < by_az.size() ? by_az[k1].first : by_az.front().first + kTwoPiF;
      const float gap = a1 - a0;
      if (gap <= params_.gap_factor * step) continue;
      const int missing = std::max(1, static_cast<int>(std::lround(gap / step)) - 1);
      const float bound =
          missing <= params_.short_gap_firings
              ? std::min(rangeOf(cloud[by_az[k].second]), rangeOf(cloud[by_az[k1].second]))
              : std::numeric_limits<float>::infinity();
      for (int j = 1; j <= missing; ++j) {
        const float az =
            wrapAngleOnce(a0 + gap * static_cast<float>(j) / static_cast<float>(missing + 1));
        if (!covered[coverBin(az)]) continue;
        ScanRay ray;
        ray.direction = direction(prof.at(az), az);
        ray.range = bound;
        ray.ring = r;
        rays_.push_back(ray);
      }
    }
  }

  // Safety net: a recovered no-return ray must not point where the scan has a return (within
  // no_return_clearance firing steps).  Catches rings split wrongly (unordered clouds, interleaved
  // lasers): such a ray would otherwise give an inserted object a return that the real firing,
  // which hit something in front, never produced.
  if (rays_.size() > num_return_rays_ && num_return_rays_ > 0) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr dirs(new pcl::PointCloud<pcl::PointXYZ>);
    dirs->resize(num_return_rays_);
    float mean_step = 0;
    for (const auto& ring : rings_) mean_step += ring.azimuth_step;
    mean_step = rings_.empty() ? params_.default_azimuth_step : mean_step / rings_.size();
    for (std::size_t i = 0; i < num_return_rays_; ++i) {
      const Eigen::Vector3f& d = rays_[i].direction;
      (*dirs)[i] = pcl::PointXYZ(d.x(), d.y(), d.z());
    }
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(dirs);
    const float radius = params_.no_return_clearance * mean_step;
    std::vector<int> idx(1);
    std::vector<float> dist(1);
    std::size_t kept = num_return_rays_;
    for (std::size_t i = num_return_rays_; i < rays_.size(); ++i) {
      const Eigen::Vector3f& d = rays_[i].direction;
      if (tree.radiusSearch(pcl::PointXYZ(d.x(), d.y(), d.z()), radius, idx, dist, 1) > 0) continue;
      rays_[kept++] = rays_[i];
    }
    rays_.resize(kept);
  }
}

}  // namespace pcl_vote3deep
