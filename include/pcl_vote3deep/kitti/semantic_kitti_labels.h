// SemanticKITTI point labels: the `.label` file of a scan (one little-endian uint32 per point of
// the scan's `.bin`, same order; the lower 16 bits are the semantic class, the upper 16 the
// instance id, 0 = no instance) and the mapping of SemanticKITTI's classes to KITTI's object
// types.  J. Behley et al., "SemanticKITTI: A Dataset for Semantic Scene Understanding of LiDAR
// Sequences", ICCV 2019.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pcl_vote3deep {

/// One point's label.
struct SemanticKittiPointLabel {
  std::uint16_t semantic = 0;  ///< SemanticKITTI class id (10 car, 30 person, 40 road, ...)
  std::uint16_t instance = 0;  ///< instance id within the scan, 0 = none
};

/// Reads a `.label` file.  `expected_points` is the point count of the scan it labels (the
/// `.bin`'s size / 16); a file whose size is not 4 * expected_points is refused.  Throws IoError
/// naming the file for a missing or unreadable file, a size that is not a multiple of 4 bytes
/// or one that does not match the scan.  The file is never read beyond its real size.
std::vector<SemanticKittiPointLabel> readSemanticKittiLabels(const std::string& path,
                                                             std::size_t expected_points);

/// A SemanticKITTI folder's scans: the ids (file stems, sorted) of DIR/velodyne/ID.bin that have
/// a DIR/labels/ID.label.  Throws IoError naming the folder if it has neither subfolder or no
/// labelled scan.
std::vector<std::string> semanticKittiScanIds(const std::string& dir);

/// The scans `ids` of a SemanticKITTI folder, checked (every labelled scan, sorted, when `ids` is
/// empty).  Throws IoError naming the folder for an id it holds no labelled scan of, or as
/// semanticKittiScanIds().
std::vector<std::string> selectSemanticKittiScans(const std::string& dir,
                                                  const std::vector<std::string>& ids);

/// Reads scan `id` of a SemanticKITTI folder: the cloud of DIR/velodyne/ID.bin into `cloud`
/// (every point, file order) and returns the labels of DIR/labels/ID.label, one per point.
/// Throws IoError naming the file for an unreadable file, a label count that is not the scan's
/// point count, or a scan with non-finite points (its labels could not be aligned with the
/// points kept).
std::vector<SemanticKittiPointLabel> loadSemanticKittiScan(const std::string& dir,
                                                           const std::string& id,
                                                           pcl::PointCloud<pcl::PointXYZI>& cloud);

/// The KITTI object type of a SemanticKITTI class: 10 car and 252 moving-car -> "Car"; 30 person
/// and 254 moving-person -> "Pedestrian"; 31 bicyclist and 253 moving-bicyclist -> "Cyclist"; 20
/// other-vehicle and 259 moving-other-vehicle -> "Van" (KITTI's evaluation ignores a car
/// detection on a van rather than counting it false); nullopt for every other class (a parked
/// bicycle or a motorcycle is no KITTI object).
std::optional<std::string> semanticKittiObjectType(std::uint16_t semantic);

/// True for SemanticKITTI's ground classes: 40 road, 44 parking, 48 sidewalk, 49 other-ground,
/// 60 lane-marking, 72 terrain.
bool isSemanticKittiGround(std::uint16_t semantic);

}  // namespace pcl_vote3deep
