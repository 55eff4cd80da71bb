#include "pcl_vote3deep/io/point_cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

namespace pcl_vote3deep {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void requireReadableFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path, "file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path, "cannot be opened for reading");
}

bool finitePoint(const pcl::PointXYZI& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
         std::isfinite(p.intensity);
}

/// Drops non-finite points in place; returns how many were dropped.
std::size_t dropNonFinite(pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::size_t before = cloud.size();
  auto end = std::remove_if(cloud.points.begin(), cloud.points.end(),
                            [](const pcl::PointXYZI& p) { return !finitePoint(p); });
  cloud.points.erase(end, cloud.points.end());
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  return before - cloud.size();
}

/// PCL's PCDReader dereferences missing header fields on malformed input (it crashes on a
/// file without FIELDS/SIZE/TYPE lines), so the header is checked here first.
void validatePcdHeader(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  std::size_t n_fields = 0, n_size = 0, n_type = 0, n_count = 0;
  long long width = -1, height = 1, points = -1;
  bool data = false;
  std::string data_kind;
  std::vector<long long> sizes, counts;
  int lineno = 0;
  while (!data && std::getline(f, line)) {
    ++lineno;
    if (lineno > 64) break;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    std::vector<std::string> tok;
    for (std::string t; in >> t;) tok.push_back(t);
    auto number = [&](const std::string& t) {
      char* end = nullptr;
      const long long v = std::strtoll(t.c_str(), &end, 10);
      if (end == t.c_str() || *end != '\0' || v < 0)
        throw IoError(path, "PCD header " + key + " value '" + t + "' is not a count", lineno);
      return v;
    };
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      n_fields = tok.size();
    else if (key == "SIZE") {
      n_size = tok.size();
      for (auto& t : tok) sizes.push_back(number(t));
    } else if (key == "TYPE")
      n_type = tok.size();
    else if (key == "COUNT") {
      n_count = tok.size();
      for (auto& t : tok) counts.push_back(number(t));
    } else if (key == "WIDTH" && tok.size() == 1)
      width = number(tok[0]);
    else if (key == "HEIGHT" && tok.size() == 1)
      height = number(tok[0]);
    else if (key == "POINTS" && tok.size() == 1)
      points = number(tok[0]);
    else if (key == "DATA" && tok.size() == 1) {
      data = true;
      data_kind = tok[0];
    } else
      throw IoError(path, "not a PCD file (unexpected header line '" + line.substr(0, 40) + "')",
                    lineno);
  }
  if (!data) throw IoError(path, "not a PCD file (no DATA line in the header)");
  if (n_fields == 0 || n_size != n_fields || n_type != n_fields || (n_count && n_count != n_fields))
    throw IoError(path, "PCD header FIELDS/SIZE/TYPE/COUNT lengths disagree or are missing");
  if (width < 0) throw IoError(path, "PCD header has no WIDTH");
  if (points < 0) points = width * height;
  if (points != width * height) throw IoError(path, "PCD header POINTS != WIDTH * HEIGHT");
  if (data_kind == "binary") {
    long long point_size = 0;
    for (std::size_t i = 0; i < sizes.size(); ++i)
      point_size += sizes[i] * (counts.empty() ? 1 : counts[i]);
    const std::streamoff header_end = f.tellg();
    f.seekg(0, std::ios::end);
    const std::streamoff total = f.tellg();
    if (header_end < 0 || total - header_end < points * point_size)
      throw IoError(path, "PCD binary data is truncated (" + std::to_string(points) +
                              " points of " + std::to_string(point_size) + " bytes expected)");
  } else if (data_kind != "ascii" && data_kind != "binary_compressed") {
    throw IoError(path,
                  "PCD header DATA '" + data_kind + "' is not ascii, binary or binary_compressed");
  }
}

/// Checks the PLY magic and header end before handing the file to pcl::PLYReader.
void validatePlyHeader(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  if (!std::getline(f, line) || line.substr(0, 3) != "ply")
    throw IoError(path, "not a PLY file (missing 'ply' magic)", 1);
  int lineno = 1;
  bool format = false;
  while (std::getline(f, line) && lineno < 1000) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("format ", 0) == 0) {
      if (line.find("ascii") == std::string::npos &&
          line.find("binary_little_endian") == std::string::npos &&
          line.find("binary_big_endian") == std::string::npos)
        throw IoError(path, "PLY format line '" + line + "' is not recognised", lineno);
      format = true;
    }
    if (line == "end_header") {
      if (!format) throw IoError(path, "PLY header has no format line");
      return;
    }
  }
  throw IoError(path, "PLY header has no end_header line");
}

}  // namespace

CloudLoadStats loadVelodyneBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  requireReadableFile(path);
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = f.tellg();
  if (size < 0) throw IoError(path, "cannot determine file size");
  if (size % 16 != 0)
    throw IoError(path, "size " + std::to_string(size) +
                            " bytes is not a multiple of 16 (float32 x, y, z, reflectance)");
  const std::size_t n = static_cast<std::size_t>(size / 16);
  std::vector<float> buf(4 * n);
  f.seekg(0);
  if (n > 0 && !f.read(reinterpret_cast<char*>(buf.data()), size))
    throw IoError(path, "read failed");
  cloud.clear();
  cloud.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZI& p = cloud.points[i];
    p.x = buf[4 * i];
    p.y = buf[4 * i + 1];
    p.z = buf[4 * i + 2];
    p.intensity = buf[4 * i + 3];
  }
  CloudLoadStats stats;
  stats.points_read = n;
  stats.points_dropped = dropNonFinite(cloud);
  return stats;
}

void saveVelodyneBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  std::vector<float> buf(4 * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    buf[4 * i] = cloud.points[i].x;
    buf[4 * i + 1] = cloud.points[i].y;
    buf[4 * i + 2] = cloud.points[i].z;
    buf[4 * i + 3] = cloud.points[i].intensity;
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw IoError(path, "cannot be opened for writing");
  f.write(reinterpret_cast<const char*>(buf.data()),
          static_cast<std::streamsize>(buf.size() * sizeof(float)));
  if (!f) throw IoError(path, "write failed");
}

CloudLoadStats loadPointCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string ext = lowerExtension(path);
  if (ext == ".bin") return loadVelodyneBin(path, cloud);
  if (ext != ".pcd" && ext != ".ply")
    throw IoError(path,
                  "unknown point cloud extension '" + ext + "' (expected .bin, .pcd or .ply)");
  requireReadableFile(path);
  if (ext == ".pcd")
    validatePcdHeader(path);
  else
    validatePlyHeader(path);
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  try {
    if (ext == ".pcd") {
      pcl::PCDReader reader;
      rc = reader.read(path, blob);
    } else {
      pcl::PLYReader reader;
      rc = reader.read(path, blob);
    }
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot parse: ") + e.what());
  }
  if (rc < 0) throw IoError(path, "cannot parse " + ext.substr(1) + " file");
  bool has_x = false, has_y = false, has_z = false;
  for (const auto& field : blob.fields) {
    has_x |= field.name == "x";
    has_y |= field.name == "y";
    has_z |= field.name == "z";
  }
  if (!has_x || !has_y || !has_z) throw IoError(path, "cloud has no x, y, z fields");
  cloud.clear();
  // Fields missing in the file (intensity) are left at their default of 0 by fromPCLPointCloud2,
  // which PCL reports through a console warning only; silence it for intensity-free clouds.
  const auto level = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  pcl::fromPCLPointCloud2(blob, cloud);
  pcl::console::setVerbosityLevel(level);
  CloudLoadStats stats;
  stats.points_read = cloud.size();
  stats.points_dropped = dropNonFinite(cloud);
  return stats;
}

void savePointCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string ext = lowerExtension(path);
  if (ext == ".bin") return saveVelodyneBin(path, cloud);
  int rc = -1;
  if (ext == ".pcd") {
    rc = pcl::io::savePCDFileBinary(path, cloud);
  } else if (ext == ".ply") {
    pcl::PLYWriter writer;
    rc = writer.write(path, cloud, true);
  } else {
    throw IoError(path,
                  "unknown point cloud extension '" + ext + "' (expected .bin, .pcd or .ply)");
  }
  if (rc < 0) throw IoError(path, "cannot write " + ext.substr(1) + " file");
}

}  // namespace pcl_vote3deep
