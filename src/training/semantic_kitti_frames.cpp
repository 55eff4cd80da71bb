// SemanticKITTI scans as labelled KITTI training frames (see semantic_kitti_frames.h).
#include "pcl_vote3deep/training/semantic_kitti_frames.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/training/scan_views.h"

namespace pcl_vote3deep {

std::vector<KittiObject> semanticKittiViewLabels(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                                 const std::vector<SemanticKittiPointLabel>& labels,
                                                 const KittiCalibration& calib,
                                                 const SemanticKittiObjectParameters& params) {
  std::vector<KittiObject> out;
  for (const SemanticKittiObject& o : semanticKittiObjects(cloud, labels, calib, params))
    if (o.in_camera_view) out.push_back(o.label);
  // Instances the trainer has no class for: the image extent of their points in front of the
  // camera (the near plane of projectBoxToImage), clipped to the image.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::map<std::pair<std::uint16_t, std::uint16_t>, Eigen::Vector4f> extent;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const SemanticKittiPointLabel& l = labels[i];
    if (l.instance == 0 || semanticKittiObjectType(l.semantic)) continue;
    const Eigen::Vector3d rect = calib.velodyneToRect(cloud[i].getVector3fMap().cast<double>());
    if (!(rect.z() > 0.1)) continue;
    const Eigen::Vector2f uv = calib.projectRectToImage(rect).cast<float>();
    auto [it, fresh] = extent.try_emplace({l.semantic, l.instance}, kInf, kInf, -kInf, -kInf);
    Eigen::Vector4f& e = it->second;
    e[0] = std::min(e[0], uv.x()), e[1] = std::min(e[1], uv.y());
    e[2] = std::max(e[2], uv.x()), e[3] = std::max(e[3], uv.y());
  }
  for (const auto& [key, e] : extent) {
    const Eigen::Vector4f b(std::max(e[0], 0.0f), std::max(e[1], 0.0f),
                            std::min(e[2], static_cast<float>(kKittiImageWidth - 1)),
                            std::min(e[3], static_cast<float>(kKittiImageHeight - 1)));
    if (b[2] >= b[0] && b[3] >= b[1]) out.push_back(dontCareLabel(b));
  }
  return out;
}

SemanticKittiFrameCounts writeSemanticKittiFrames(const std::string& dir,
                                                  const std::vector<std::string>& ids,
                                                  const std::string& out_dir,
                                                  const KittiCalibration& reference,
                                                  const SemanticKittiObjectParameters& params) {
  namespace fs = std::filesystem;
  const std::vector<std::string> scans = selectSemanticKittiScans(dir, ids);
  const fs::path out(out_dir);
  for (const char* sub : {"velodyne", "calib", "label_2"}) {
    std::error_code ec;
    fs::create_directories(out / sub, ec);
    if (ec) throw IoError((out / sub).string(), "could not be created: " + ec.message());
  }
  const std::vector<ScanView> views = fullScanViews(reference);
  SemanticKittiFrameCounts counts;
  for (const std::string& id : scans) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    const auto labels = loadSemanticKittiScan(dir, id, cloud);
    ++counts.scans;
    for (std::size_t k = 0; k < views.size(); ++k) {
      const std::string frame = id + "_v" + std::to_string(k);
      const std::vector<KittiObject> lines =
          semanticKittiViewLabels(cloud, labels, views[k].calibration, params);
      for (const KittiObject& o : lines) {
        if (o.isDontCare())
          ++counts.dont_care;
        else
          ++counts.objects[o.type];
      }
      saveVelodyneBin((out / "velodyne" / (frame + ".bin")).string(), cloud);
      views[k].calibration.save((out / "calib" / (frame + ".txt")).string());
      writeKittiLabels((out / "label_2" / (frame + ".txt")).string(), lines);
      ++counts.frames;
    }
  }
  return counts;
}

}  // namespace pcl_vote3deep
