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

/// Points whose |intensity| exceeds this are dropped (and counted): their squares overflow float,
/// so no feature of them would be finite.
constexpr float kMaxAbsIntensity = 1e18f;

/// What a load did.
struct CloudLoadStats {
  std::size_t points_read = 0;             ///< points in the file
  std::size_t points_dropped = 0;          ///< points removed: non-finite, or |intensity| too large
  std::size_t intensity_out_of_range = 0;  ///< of those, |intensity| > kMaxAbsIntensity
};

/// Reads a KITTI velodyne .bin file.  Throws IoError if the file is missing or unreadable or
/// its size is not a multiple of 16 bytes.  The cloud is dense (non-finite points dropped).
CloudLoadStats loadVelodyneBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Writes a cloud as a KITTI velodyne .bin file.  Throws IoError on failure.
void saveVelodyneBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Loads .bin, .pcd or .ply (by extension, case-insensitive).  PCD/PLY fields x, y, z and
/// intensity (PLY: also scalar_intensity or reflectance) of any numeric type (float, double,
/// 8-64-bit integers) are converted to float; files without intensity load with intensity 0.
/// Every size a header declares is checked against the file's size and hard limits (2^28
/// points, 1 MiB of header) before anything is allocated.  Throws IoError naming the file (and
/// the line for text) for unknown extensions or bad files; docs/reliability.md lists what each
/// format refuses.
CloudLoadStats loadPointCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Saves by extension (.bin, .pcd binary, .ply binary little-endian).  Throws IoError if the
/// file cannot be written completely (checked after it is closed).
void savePointCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud);

}  // namespace pcl_vote3deep
