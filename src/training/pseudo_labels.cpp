// Pseudo-labels for self-training (see pseudo_labels.h).
#include "pcl_vote3deep/training/pseudo_labels.h"

#include <filesystem>
#include <memory>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/kitti/kitti_results.h"
#include "pcl_vote3deep/training/scan_views.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;

PseudoLabelCounts& PseudoLabelCounts::operator+=(const PseudoLabelCounts& o) {
  scans += o.scans;
  labelled_frames += o.labelled_frames;
  views += o.views;
  positives += o.positives;
  ignored += o.ignored;
  in_labelled_view += o.in_labelled_view;
  return *this;
}

std::vector<UnlabelledScan> listUnlabelledScans(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw TrainingDataError(dir + ": unlabelled data folder does not exist");
  std::unique_ptr<FrameSource> src;
  try {
    src = std::make_unique<FrameSource>(dir);
  } catch (const std::exception& e) {
    throw TrainingDataError(e.what());
  }
  if (!src->unreadableEntries().empty()) {
    const UnreadableEntry& u = src->unreadableEntries().front();
    throw TrainingDataError(u.path + ": " + u.message + " (unlabelled data folder " + dir + ")");
  }
  std::vector<UnlabelledScan> scans;
  for (const std::string& id : src->ids()) {
    UnlabelledScan s;
    s.id = id;
    s.cloud_path = src->cloudPath(id);
    const std::string label = src->labelPath(id), calib = src->calibPath(id);
    if (!label.empty() && fs::is_regular_file(label, ec) && fs::is_regular_file(calib, ec)) {
      try {
        s.labels = readKittiLabels(label);
        s.calibration = KittiCalibration::load(calib);
      } catch (const std::exception& e) {
        throw TrainingDataError(e.what());
      }
    }
    scans.push_back(std::move(s));
  }
  return scans;
}

namespace {

/// Which detections are centred inside calib's camera view (the frustum filter's rule).
std::vector<bool> centredInView(const std::vector<Detection>& dets, const KittiCalibration& calib) {
  auto centres = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  for (const Detection& d : dets) {
    pcl::PointXYZI p;
    p.getVector3fMap() = d.box.center();
    p.intensity = 0.0f;
    centres->push_back(p);
  }
  CameraFrustumFilter<pcl::PointXYZI> view;
  view.setCalibration(calib);
  view.setInputCloud(centres);
  pcl::Indices inside;
  view.filter(inside);
  std::vector<bool> out(dets.size(), false);
  for (const auto i : inside) out[static_cast<std::size_t>(i)] = true;
  return out;
}

}  // namespace

PseudoLabelCounts writePseudoLabelledViews(const Model& model, const UnlabelledScan& scan,
                                           const KittiCalibration& reference,
                                           const std::string& id_prefix, const std::string& out_dir,
                                           const PseudoLabelOptions& options) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadTrainingCloud(scan.cloud_path, *cloud);
  const std::string& cls = model.metadata.class_name;
  Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(model);
  detector.setScoreThreshold(cls, options.ignore_threshold);
  if (options.threads > 0) detector.setNumThreads(options.threads);
  detector.setInputCloud(cloud);
  std::vector<Detection> dets;
  try {
    detector.detect(dets);
  } catch (const std::runtime_error& e) {  // e.g. a cloud off the model's intensity scale
    throw TrainingDataError(scan.cloud_path + ": " + e.what());
  }

  PseudoLabelCounts counts;
  counts.scans = 1;
  std::vector<bool> dropped(dets.size(), false);
  if (scan.calibration) {
    counts.labelled_frames = 1;
    dropped = centredInView(dets, *scan.calibration);
  }
  for (std::size_t i = 0; i < dets.size(); ++i) {
    if (dropped[i])
      ++counts.in_labelled_view;
    else if (dets[i].score >= options.positive_threshold)
      ++counts.positives;
    else
      ++counts.ignored;
  }
  // The labelled frame's own objects, as sensor-frame boxes with their labels.
  std::vector<std::pair<OrientedBox, const KittiObject*>> real;
  if (scan.calibration)
    for (const KittiObject& o : scan.labels)
      if (!o.isDontCare()) real.emplace_back(sensorBoxFromLabel(o, *scan.calibration), &o);

  const std::vector<ScanView> views =
      scan.calibration ? outsideViews(*scan.calibration) : fullScanViews(reference);
  for (const char* sub : {"velodyne", "calib", "label_2"})
    fs::create_directories(fs::path(out_dir) / sub);
  const fs::path target = fs::weakly_canonical(fs::absolute(scan.cloud_path));
  for (std::size_t k = 0; k < views.size(); ++k) {
    const KittiCalibration& calib = views[k].calibration;
    const std::string id = id_prefix + scan.id + "_v" + std::to_string(k);
    std::vector<KittiObject> lines;
    for (const auto& [box, label] : real) {
      KittiObject o = labelFromSensorBox(box, label->type, calib);
      const auto b = calib.projectBoxToImage(o);
      if (!b) continue;
      o.bbox = b->cast<float>();
      o.occlusion = label->occlusion;
      lines.push_back(o);
    }
    for (std::size_t i = 0; i < dets.size(); ++i) {
      if (dropped[i]) continue;
      auto r = toKittiResult(dets[i], calib);
      if (!r) continue;  // does not project into this view
      lines.push_back(dets[i].score >= options.positive_threshold ? *r : dontCareLabel(r->bbox));
    }
    const fs::path link =
        fs::path(out_dir) / "velodyne" / (id + fs::path(scan.cloud_path).extension().string());
    std::error_code ec;
    fs::remove(link, ec);
    fs::create_symlink(target, link, ec);
    if (ec) throw IoError(link.string(), "cannot link to " + target.string() + ": " + ec.message());
    calib.save((fs::path(out_dir) / "calib" / (id + ".txt")).string());
    writeKittiLabels((fs::path(out_dir) / "label_2" / (id + ".txt")).string(), lines);
    ++counts.views;
  }
  return counts;
}

}  // namespace pcl_vote3deep
