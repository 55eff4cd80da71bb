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
    throw IoError(path, "unknown point cloud extension '" + ext + "' (expected .bin, .pcd or .ply)");
  requireReadableFile(path);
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
    throw IoError(path, "unknown point cloud extension '" + ext + "' (expected .bin, .pcd or .ply)");
  }
  if (rc < 0) throw IoError(path, "cannot write " + ext.substr(1) + " file");
}

}  // namespace pcl_vote3deep
