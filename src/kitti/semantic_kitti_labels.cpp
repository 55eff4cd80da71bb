// SemanticKITTI `.label` files (see semantic_kitti_labels.h).
#include "pcl_vote3deep/kitti/semantic_kitti_labels.h"

#include <algorithm>
#include <filesystem>

#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace pcl_vote3deep {

std::vector<SemanticKittiPointLabel> readSemanticKittiLabels(const std::string& path,
                                                             std::size_t expected_points) {
  const std::uint64_t size = fileSize(path);
  if (size % 4 != 0)
    throw IoError(path, "SemanticKITTI label file of " + std::to_string(size) +
                            " bytes: not a whole number of 4-byte labels");
  if (size / 4 != expected_points)
    throw IoError(path, "SemanticKITTI label file holds " + std::to_string(size / 4) +
                            " labels, its scan " + std::to_string(expected_points) + " points");
  const std::string bytes = readWholeFile(path, size);
  if (bytes.size() != size)
    throw IoError(path, "SemanticKITTI label file changed size while it was read");
  std::vector<SemanticKittiPointLabel> out(expected_points);
  for (std::size_t i = 0; i < expected_points; ++i) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + 4 * i);
    const std::uint32_t v =
        static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
        (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
    out[i].semantic = static_cast<std::uint16_t>(v & 0xFFFFu);
    out[i].instance = static_cast<std::uint16_t>(v >> 16);
  }
  return out;
}

std::vector<std::string> semanticKittiScanIds(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path velodyne = fs::path(dir) / "velodyne", labels = fs::path(dir) / "labels";
  std::error_code ec;
  if (!fs::is_directory(velodyne, ec) || !fs::is_directory(labels, ec))
    throw IoError(dir, "is no SemanticKITTI folder (needs velodyne/ and labels/)");
  std::vector<std::string> ids;
  for (const auto& entry : fs::directory_iterator(velodyne, ec)) {
    if (entry.path().extension() != ".bin") continue;
    const std::string id = entry.path().stem().string();
    if (fs::exists(labels / (id + ".label"), ec)) ids.push_back(id);
  }
  if (ec) throw IoError(dir, "cannot be listed: " + ec.message());
  if (ids.empty())
    throw IoError(dir, "holds no scan with both velodyne/ID.bin and labels/ID.label");
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<std::string> selectSemanticKittiScans(const std::string& dir,
                                                  const std::vector<std::string>& ids) {
  const std::vector<std::string> all = semanticKittiScanIds(dir);
  for (const std::string& id : ids)
    if (std::find(all.begin(), all.end(), id) == all.end())
      throw IoError(dir, "holds no labelled scan '" + id + "' (velodyne/" + id +
                             ".bin and labels/" + id + ".label)");
  return ids.empty() ? all : ids;
}

std::vector<SemanticKittiPointLabel> loadSemanticKittiScan(const std::string& dir,
                                                           const std::string& id,
                                                           pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string bin = (std::filesystem::path(dir) / "velodyne" / (id + ".bin")).string();
  const std::string label = (std::filesystem::path(dir) / "labels" / (id + ".label")).string();
  const CloudLoadStats stats = loadVelodyneBin(bin, cloud);
  if (stats.points_dropped > 0)
    throw IoError(bin, std::to_string(stats.points_dropped) +
                           " non-finite points: the scan's labels cannot be aligned with it");
  return readSemanticKittiLabels(label, stats.points_read);
}

std::optional<std::string> semanticKittiObjectType(std::uint16_t semantic) {
  switch (semantic) {
    case 10:
    case 252:
      return std::string("Car");
    case 30:
    case 254:
      return std::string("Pedestrian");
    case 31:
    case 253:
      return std::string("Cyclist");
    case 20:
    case 259:
      return std::string("Van");
    default:
      return std::nullopt;
  }
}

bool isSemanticKittiGround(std::uint16_t semantic) {
  return semantic == 40 || semantic == 44 || semantic == 48 || semantic == 49 || semantic == 60 ||
         semantic == 72;
}

}  // namespace pcl_vote3deep
