#include "pcl_vote3deep/io/point_cloud_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <vector>

#include "cloud_fields.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/pcd_file.h"

namespace pcl_vote3deep {

namespace io_detail {

bool parseAsciiNumber(const std::string& token, double& value) {
  if (token.empty()) return false;
  const char* s = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(s, &end);
  if (end == s || *end != '\0') return false;
  // Out-of-range magnitudes (1e400) come back as +-HUGE_VAL with ERANGE: non-finite, dropped.
  return true;
}

void splitTokens(const std::string& line, std::vector<std::string>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < n && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) tokens.emplace_back(line, b, i - b);
  }
}

void checkCloudFits(const std::string& path, std::uint64_t n) {
  if (n > maxCloudPoints())
    throw IoError(path, std::to_string(n) + " points are more than the " +
                            std::to_string(maxCloudPoints()) + " this machine's memory holds (" +
                            std::to_string(kCloudBytesPerPoint) + " bytes a point)");
}

CloudLoadStats finishCloud(pcl::PointCloud<pcl::PointXYZI>& cloud, std::uint64_t points_read,
                           const std::string& intensity_field) {
  CloudLoadStats stats;
  stats.points_read = static_cast<std::size_t>(points_read);
  stats.has_intensity = !intensity_field.empty();
  stats.intensity_field = intensity_field;
  auto end = std::remove_if(cloud.points.begin(), cloud.points.end(), [&](const pcl::PointXYZI& p) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
          std::isfinite(p.intensity))) {
      ++stats.points_dropped;
      return true;
    }
    if (std::abs(p.intensity) > kMaxAbsIntensity) {
      ++stats.points_dropped;
      ++stats.intensity_out_of_range;
      return true;
    }
    return false;
  });
  cloud.points.erase(end, cloud.points.end());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const float v = cloud.points[i].intensity;
    stats.intensity_min = i == 0 ? v : std::min(stats.intensity_min, v);
    stats.intensity_max = i == 0 ? v : std::max(stats.intensity_max, v);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  return stats;
}

}  // namespace io_detail

namespace {

std::string lowerCase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string lowerExtension(const std::string& path) {
  return lowerCase(std::filesystem::path(path).extension().string());
}

std::string unknownExtension(const std::string& ext) {
  return "unknown point cloud extension '" + ext + "' (expected .bin, .pcd or .ply)";
}

/// A .bin whose points are not 4 float32 (x, y, z, reflectance) still reads as such when its
/// size is a multiple of 16: float64 values (the low halves of doubles read as floats have
/// random exponents) and 5 float32 per point (the columns shift from point to point: the
/// reflectance column holds coordinates, half of them negative).  Throws IoError naming the
/// layout the file probably has, when more than 10 % of the points (of at least 100) have a
/// finite coordinate beyond 10^6 m, or a negative reflectance: in a KITTI scan none do.
void checkVelodyneLayout(const std::string& path, std::uint64_t size,
                         const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  constexpr float kMaxCoordinate = 1e6f;  // 1000 km: millimetre clouds still pass (and are warned)
  std::size_t absurd = 0, negative = 0;
  for (const pcl::PointXYZI& p : cloud.points) {
    // Non-finite points are dropped and counted as before (an all-NaN scan is a scan with no
    // points, not another layout).
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate &&
          std::abs(p.z) <= kMaxCoordinate))
      ++absurd;
    // Reflectances dropped anyway (|value| > kMaxAbsIntensity) are counted there, not here.
    if (p.intensity < 0.0f && p.intensity >= -kMaxAbsIntensity) ++negative;
  }
  // A layout shows in many points: a handful (a test file, a crop) proves none.
  constexpr std::size_t kMinPoints = 100;
  const std::size_t n = cloud.size();
  if (n < kMinPoints || (10 * absurd <= n && 10 * negative <= n)) return;
  const auto pct = [n](std::size_t k) { return std::to_string((100 * k + n / 2) / n) + " %"; };
  std::string seen;
  if (10 * absurd > n) seen = pct(absurd) + " of the points have a coordinate beyond 1000 km";
  if (10 * negative > n)
    seen += (seen.empty() ? "" : ", ") + pct(negative) + " a negative reflectance";
  std::string guess;
  if (10 * absurd > n)
    guess = "float64 values (" + std::to_string(size / 32) + " points of 4 doubles)";
  if (size % 20 == 0)
    guess += (guess.empty() ? "" : ", or ") +
             std::string("5 float32 per point (x, y, z, intensity and a ring or time field: ") +
             std::to_string(size / 20) + " points)";
  throw IoError(
      path, "is not a KITTI velodyne .bin of 4 float32 per point (x, y, z, reflectance): " + seen +
                (guess.empty() ? std::string() : "; the file may hold " + guess) +
                "; convert it to x, y, z, reflectance float32 (or to a .pcd with named fields)");
}

}  // namespace

std::uint64_t maxCloudPoints() {
  static const std::uint64_t cap = [] {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return io_detail::kMaxCloudPoints;
    const std::uint64_t memory =
        static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
    return std::min(io_detail::kMaxCloudPoints, memory / kCloudBytesPerPoint);
  }();
  return cap;
}

int intensityFieldRank(const std::string& name) {
  static const char* kNames[] = {"intensity", "scalar_intensity", "reflectance", "remission", "i"};
  const std::string n = lowerCase(name);
  for (int r = 0; r < static_cast<int>(sizeof(kNames) / sizeof(kNames[0])); ++r)
    if (n == kNames[r]) return r;
  return -1;
}

CloudLoadStats loadVelodyneBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::uint64_t size = fileSize(path);
  if (size % 16 != 0)
    throw IoError(path, "size " + std::to_string(size) +
                            " bytes is not a multiple of 16 (float32 x, y, z, reflectance)");
  const std::uint64_t n = size / 16;
  io_detail::checkCloudFits(path, n);
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw IoError(path, "cannot be opened for reading");
  cloud.clear();
  try {
    cloud.points.resize(static_cast<std::size_t>(n));
  } catch (const std::bad_alloc&) {
    throw IoError(path, "out of memory for " + std::to_string(n) + " points (" +
                            std::to_string(size) + " bytes)");
  }
  // Read in chunks: no second whole-file buffer.
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<float> buf(4 * kChunk);
  for (std::size_t i = 0; i < n;) {
    const std::size_t m = std::min<std::size_t>(kChunk, static_cast<std::size_t>(n) - i);
    if (std::fread(buf.data(), 16, m, f.get()) != m)
      throw IoError(path, "read failed at point " + std::to_string(i) + " (file changed?)");
    for (std::size_t k = 0; k < m; ++k) {
      pcl::PointXYZI& p = cloud.points[i + k];
      p.x = buf[4 * k];
      p.y = buf[4 * k + 1];
      p.z = buf[4 * k + 2];
      p.intensity = buf[4 * k + 3];
    }
    i += m;
  }
  checkVelodyneLayout(path, size, cloud);
  return io_detail::finishCloud(cloud, n, "reflectance");
}

void saveVelodyneBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  std::string bytes(16 * cloud.size(), '\0');
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float v[4] = {cloud.points[i].x, cloud.points[i].y, cloud.points[i].z,
                        cloud.points[i].intensity};
    std::memcpy(&bytes[16 * i], v, 16);
  }
  writeWholeFile(path, bytes);
}

CloudLoadStats loadPointCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string ext = lowerExtension(path);
  if (ext == ".bin") return loadVelodyneBin(path, cloud);
  if (ext == ".pcd") return io_detail::readPcdFile(path, cloud);
  if (ext == ".ply") return io_detail::readPlyFile(path, cloud);
  throw IoError(path, unknownExtension(ext));
}

namespace {
void savePlyBinary(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment pcl_vote3deep\nelement vertex " +
                    std::to_string(cloud.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n"
                    "property float intensity\nend_header\n";
  const std::size_t header = out.size();
  out.resize(header + 16 * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float v[4] = {cloud.points[i].x, cloud.points[i].y, cloud.points[i].z,
                        cloud.points[i].intensity};
    std::memcpy(&out[header + 16 * i], v, 16);
  }
  writeWholeFile(path, out);
}
}  // namespace

void savePointCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string ext = lowerExtension(path);
  if (ext == ".bin") return saveVelodyneBin(path, cloud);
  if (ext == ".pcd") return savePcdBinary(path, cloud);
  if (ext == ".ply") return savePlyBinary(path, cloud);
  throw IoError(path, unknownExtension(ext));
}

}  // namespace pcl_vote3deep
