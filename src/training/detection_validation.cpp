#include "pcl_vote3deep/training/detection_validation.h"

#include <cctype>
#include <stdexcept>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/kitti_results.h"

namespace pcl_vote3deep {

namespace {
KittiClass kittiClassOf(const std::string& name) {
  std::string c;
  for (char ch : name) c += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (c == "car") return KittiClass::kCar;
  if (c == "pedestrian") return KittiClass::kPedestrian;
  if (c == "cyclist") return KittiClass::kCyclist;
  throw std::invalid_argument("validateModel: class '" + name +
                              "' has no KITTI metric (Car, Pedestrian, Cyclist)");
}
}  // namespace

void detectValidationFrames(const Model& model, const TrainingSet& set,
                            const ValidationOptions& options, std::vector<FrameLabels>& gt,
                            std::vector<FrameLabels>& results) {
  gt.clear();
  results.clear();
  Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(model);  // the model's orientation bins and span
  detector.setScoreThreshold(model.metadata.class_name, options.score_threshold);
  if (options.threads > 0) detector.setNumThreads(options.threads);
  CameraFrustumFilter<pcl::PointXYZI> view;
  for (const TrainingFrame& f : set.frames()) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
    loadPointCloud(f.cloud_path, *cloud);
    view.setCalibration(f.calibration);
    view.setInputCloud(cloud);
    auto in_view = std::make_shared<pcl::Indices>();
    view.filter(*in_view);
    detector.setInputCloud(cloud);
    detector.setIndices(in_view);
    std::vector<Detection> dets;
    detector.detect(dets);
    const std::string key = std::to_string(f.folder) + "/" + f.id;
    gt.push_back(FrameLabels{key, f.labels});
    // The limit counts the detections in the image, as the benchmark sees them.
    results.push_back(FrameLabels{key, toKittiResults(dets, f.calibration, kKittiImageWidth,
                                                      kKittiImageHeight, options.max_detections)});
  }
}

ValidationResult validateModel(const Model& model, const TrainingSet& set,
                               const ValidationOptions& options) {
  const KittiClass cls = kittiClassOf(model.metadata.class_name);
  std::vector<FrameLabels> gt, results;
  detectValidationFrames(model, set, options, gt, results);
  KittiEvaluator::Options eo;
  eo.orientation = false;
  KittiEvaluator evaluator(eo);
  const KittiEvaluationResult r = evaluator.evaluate(gt, results);
  ValidationResult v;
  const KittiApResult& img = r.get(KittiMetric::kImage, cls, KittiDifficulty::kModerate);
  const KittiApResult& bev = r.get(KittiMetric::kBev, cls, KittiDifficulty::kModerate);
  const KittiApResult& b3 = r.get(KittiMetric::k3d, cls, KittiDifficulty::kModerate);
  v.valid = img.n_gt > 0;
  v.n_gt = img.n_gt;
  v.n_detections = img.n_detections;
  v.ap_image = img.ap_11;
  v.ap40_image = img.ap_40;
  v.ap_image_recall = img.ap_11_recall;
  v.ap_bev = bev.ap_11;
  v.ap_3d = b3.ap_11;
  v.ap40_3d = b3.ap_40;
  eo.loose_overlap = true;
  const KittiEvaluationResult rl = KittiEvaluator(eo).evaluate(gt, results);
  v.ap_image_loose = rl.get(KittiMetric::kImage, cls, KittiDifficulty::kModerate).ap_11;
  v.ap_3d_loose = rl.get(KittiMetric::k3d, cls, KittiDifficulty::kModerate).ap_11;
  v.recall = img.recall;
  v.precision = img.precision;
  return v;
}

}  // namespace pcl_vote3deep
