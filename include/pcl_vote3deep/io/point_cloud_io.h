// Point cloud files: KITTI velodyne .bin (float32 x, y, z, reflectance), .pcd and .ply (through
// pcl::io), with one loader that picks the format by extension.  Non-finite points are dropped
// and counted, never propagated.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// Points whose |intensity| exceeds this are dropped (and counted): their squares overflow float,
/// so no feature of them would be finite.
constexpr float kMaxAbsIntensity = 1e18f;

/// Peak memory per point of reading and detecting on a cloud: the file's bytes, the cloud, the
/// cropped copy, the feature grids and scores, with a margin (the measurement:
/// docs/reliability.md, "Point cap").
constexpr std::uint64_t kCloudBytesPerPoint = 176;

/// The most points a reader accepts: what this machine's memory holds at kCloudBytesPerPoint
/// (at most 2^28).  A larger cloud is refused from its header or size, before allocating.
std::uint64_t maxCloudPoints();

/// What a load did.
struct CloudLoadStats {
  std::size_t points_read = 0;             ///< points in the file
  std::size_t points_dropped = 0;          ///< points removed: non-finite, or |intensity| too large
  std::size_t intensity_out_of_range = 0;  ///< of those, |intensity| > kMaxAbsIntensity
  /// Whether the file has an intensity field (see intensityFieldRank); without one every
  /// point's intensity is 0, which the models cannot use (the apps refuse such clouds unless
  /// given a constant).
  bool has_intensity = true;
  std::string intensity_field;  ///< the field read as intensity ("reflectance" for .bin)
  float intensity_min = 0.0f;   ///< range of the kept points' intensities (0, 0 if none)
  float intensity_max = 0.0f;
  /// The full scale the intensity field's type proves (typeFullScale, io/scalar_field.h: 255 for
  /// unsigned 8-bit, 65535 for unsigned 16-bit); 0 for float fields, .bin files and clouds
  /// without intensity.
  float intensity_type_scale = 0.0f;
  /// A PCD's VIEWPOINT (tx ty tz qw qx qy qz, as written) when it is not the identity; empty
  /// otherwise.  The points are read as stored (the detector takes them as the sensor frame),
  /// not moved by it: the apps warn that it is not applied.
  std::string viewpoint;
};

/// Whether a PCD/PLY field name is read as intensity, and how strongly: 0 for "intensity", then
/// "scalar_intensity" (CloudCompare), "reflectance", "remission", "i" (case-insensitive); -1
/// for any other name.  "reflectivity" (Ouster's calibrated return strength, next to its
/// "intensity") is not read: a cloud with only it is a cloud without intensity.
int intensityFieldRank(const std::string& name);

/// Reads a KITTI velodyne .bin file.  Throws IoError if the file is missing or unreadable or
/// its size is not a multiple of 16 bytes.  The cloud is dense (non-finite points dropped).
CloudLoadStats loadVelodyneBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Writes a cloud as a KITTI velodyne .bin file.  Throws IoError on failure.
void saveVelodyneBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Loads .bin, .pcd or .ply (by extension, case-insensitive).  PCD/PLY fields x, y, z and
/// intensity (the best-ranked name of intensityFieldRank) of any numeric type (float, double,
/// 8-64-bit integers) are converted to float, on the file's own scale; files without intensity
/// load with intensity 0 and has_intensity false.  Every size a header declares is checked
/// against the file's size and hard limits (maxCloudPoints(), 1 MiB of header) before anything
/// is allocated.  Throws IoError naming the file (and the line for text) for unknown extensions
/// or bad files; docs/reliability.md lists what each
/// format refuses.
CloudLoadStats loadPointCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud);

/// Saves by extension (.bin, .pcd binary, .ply binary little-endian).  Throws IoError if the
/// file cannot be written completely (checked after it is closed).
void savePointCloud(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud);

}  // namespace pcl_vote3deep
