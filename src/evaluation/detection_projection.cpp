// Projection of 3D detections into the image (see detection_projection.h).
#include "pcl_vote3deep/evaluation/detection_projection.h"

#include <cmath>
#include <fstream>

#include "pcl_vote3deep/kitti/kitti_box.h"

namespace pcl_vote3deep {

ProjectionStats projectDetectionsToImage(std::vector<KittiObject>& detections,
                                         const KittiCalibration& calibration, int image_width,
                                         int image_height) {
  ProjectionStats stats;
  std::vector<KittiObject> kept;
  kept.reserve(detections.size());
  for (KittiObject& d : detections) {
    if (!(d.height > 0 && d.width > 0 && d.length > 0)) {
      ++stats.discarded;
      continue;
    }
    const auto box = calibration.projectBoxToImage(d, image_width, image_height);
    if (!box) {
      ++stats.discarded;
      continue;
    }
    d.bbox = box->cast<float>();
    if (d.alpha == -10.0f) {
      d.alpha = observationAngle(d.rotation_y, d.location);
    }
    kept.push_back(d);
    ++stats.kept;
  }
  detections.swap(kept);
  return stats;
}

std::optional<std::pair<int, int>> readPngImageSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  unsigned char h[24];
  if (!in.read(reinterpret_cast<char*>(h), sizeof(h))) return std::nullopt;
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i)
    if (h[i] != kSig[i]) return std::nullopt;
  if (h[12] != 'I' || h[13] != 'H' || h[14] != 'D' || h[15] != 'R') return std::nullopt;
  auto be32 = [&](int o) {
    return static_cast<int>((static_cast<unsigned>(h[o]) << 24) | (h[o + 1] << 16) |
                            (h[o + 2] << 8) | h[o + 3]);
  };
  const int w = be32(16), ht = be32(20);
  if (w <= 0 || ht <= 0) return std::nullopt;
  return std::make_pair(w, ht);
}

}  // namespace pcl_vote3deep
