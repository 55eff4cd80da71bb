// Private to the io module: the limits every reader enforces, and the conversion of x, y, z,
// intensity of any numeric type to pcl::PointXYZI (the scalar types and their reading:
// pcl_vote3deep/io/scalar_field.h, shared with the ROS node).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/io/scalar_field.h"

namespace pcl_vote3deep {
namespace io_detail {

/// Largest point count a header may declare (a KITTI frame holds ~120k points); what is
/// allocated is bounded further by maxCloudPoints() (checkCloudFits).
constexpr std::uint64_t kMaxCloudPoints = std::uint64_t(1) << 28;

/// Throws IoError naming path if n points are more than maxCloudPoints(); called once the
/// declared count is known to agree with the file's size, before the points are allocated.
void checkCloudFits(const std::string& path, std::uint64_t n);

/// The fields' names as intensity: index of the best-ranked intensity name, or -1 (none).
template <typename Names>
int bestIntensityField(const Names& names) {
  int best = -1, best_rank = 1 << 30;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int r = intensityFieldRank(names[i]);
    if (r >= 0 && r < best_rank) {
      best = static_cast<int>(i);
      best_rank = r;
    }
  }
  return best;
}
/// Largest PCD/PLY header read; headers are text of a few hundred bytes plus comments.
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;
/// Largest cloud file read into memory.
constexpr std::uint64_t kMaxCloudFileBytes = std::uint64_t(16) << 30;

/// Parses a whole ascii token as a number ("nan", "inf" accepted: such points are dropped
/// later).  Returns false for anything else.
bool parseAsciiNumber(const std::string& token, double& value);

/// Drops non-finite points in place (dense result) and fills the stats: the intensity field's
/// name ("" = none, has_intensity false) and the kept points' intensity range.
CloudLoadStats finishCloud(pcl::PointCloud<pcl::PointXYZI>& cloud, std::uint64_t points_read,
                           const std::string& intensity_field);

/// a * b, or false on overflow.
inline bool mulChecked(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  if (a != 0 && b > UINT64_MAX / a) return false;
  out = a * b;
  return true;
}

/// Reads the text line starting at bytes[pos] (without its '\n', at most max_length characters)
/// into line and moves pos past the line's end.
inline void nextLine(const std::string& bytes, std::size_t& pos, std::string& line,
                     std::size_t max_length = std::string::npos) {
  std::size_t end = bytes.find('\n', pos);
  if (end == std::string::npos) end = bytes.size();
  line.assign(bytes, pos, std::min(end - pos, max_length));
  pos = end + 1;
}

/// Appends the point of the values read for x, y, z and intensity (in that order; intensity 0
/// where the cloud has none): the one assembly of a PointXYZI from a reader's values (the PCD
/// ascii and the PLY readers; the binary PCD reader writes fields in place).
inline void appendXyzi(const double (&v)[4], pcl::PointCloud<pcl::PointXYZI>& cloud) {
  pcl::PointXYZI p;
  p.x = static_cast<float>(v[0]);
  p.y = static_cast<float>(v[1]);
  p.z = static_cast<float>(v[2]);
  p.intensity = static_cast<float>(v[3]);
  cloud.points.push_back(p);
}

/// Splits a text line into white-space separated tokens.
void splitTokens(const std::string& line, std::vector<std::string>& tokens);

CloudLoadStats readPcdFile(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);
CloudLoadStats readPlyFile(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

}  // namespace io_detail
}  // namespace pcl_vote3deep
