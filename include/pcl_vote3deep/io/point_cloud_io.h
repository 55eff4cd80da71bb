// Point cloud files: KITTI velodyne .bin (float32 x, y, z, reflectance), .pcd and .ply (through
// pcl::io), with one loader that picks the format by extension.  Non-finite points are dropped
// and counted, never propagated.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <string>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// What a load did.
struct CloudLoadStats {
  std::size_t points_read = 0;     ///< points in the file
  std::size_t points_dropped = 0;  ///< non-finite points removed
};

/// Reads a KITTI velodyne .bin file.  Throws IoError if the file is missing or unreadable or
/// its size is not a multiple of 16 bytes.  The cloud is dense (non-finite points dropped).
CloudLoadStats loadVelodyneBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Writes a cloud as a KITTI velodyne .bin file.  Throws IoError on failure.
void saveVelodyneBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Loads .bin, .pcd or .ply (by extension, case-insensitive).  PCD/PLY files without an
/// intensity field load with intensity 0.  Throws IoError for unknown extensions or bad files.
CloudLoadStats loadPointCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Saves by extension (.bin, .pcd binary, .ply binary).  Throws IoError on failure.
void savePointCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud);

}  // namespace pcl_vote3deep
