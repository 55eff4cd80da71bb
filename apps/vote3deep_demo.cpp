// vote3deep_demo: detection on one frame, shown -- prints the detections and writes a
// bird's-eye-view PNG (points, detections thick and ground truth thin, both in their class
// colour, a legend and a distance scale) and, with an image and a calibration, the camera image
// with the projected 3D boxes and the same legend.  Without a calibration the detections are
// still drawn (in the sensor frame); the ground truth needs one.
//
//   vote3deep_demo FRAME [-c|--calib FILE] [--image FILE] [--labels FILE] [-m|--models DIR]
//                  [--classes A,B] [-o|--output PREFIX] [--orientations N] [-t|--threads T]
//                  [--threshold S] [--top K]
//
// FRAME is a cloud file (.bin, .pcd, .ply).  In a KITTI tree (.../velodyne/ID.bin) the frame's
// calib/, image_2/ and label_2/ files are used unless given.  Writes PREFIX_bev.png and
// PREFIX_camera.png (PREFIX defaults to the frame id in the current folder).
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "detector_options.h"
#include "input_notes.h"
#include "intensity_options.h"
#include "model_directory.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/kitti/kitti_results.h"
#include "pcl_vote3deep/render/bird_eye_view.h"
#include "pcl_vote3deep/render/camera_view.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace pcl_vote3deep;
using pcl_vote3deep::app::UsageError;

namespace {

/// The KITTI sibling of a velodyne file: .../velodyne/ID.bin -> .../<folder>/ID<ext>, if it
/// exists.
std::string sibling(const fs::path& frame, const std::string& folder, const std::string& ext) {
  if (frame.parent_path().filename() != "velodyne") return "";
  const fs::path p = frame.parent_path().parent_path() / folder / (frame.stem().string() + ext);
  std::error_code ec;
  return fs::exists(p, ec) ? p.string() : "";
}

int body(int argc, char** argv) {
  std::string frame, calib_file, image_file, labels_file, models_dir, prefix, classes,
      orientations_text = "0", threads_text = "0", threshold_text, top_text = "0",
      intensity_scale_text = "auto", intensity_constant_text;
  app::RefinementOptions refine;
  po::options_description opts("vote3deep_demo FRAME [options]");
  opts.add_options()("help,h", "this help")(
      "calib,c", po::value(&calib_file), "KITTI calib file (default: the frame's in a KITTI tree)")(
      "image", po::value(&image_file), "camera image PNG (default: the frame's image_2)")(
      "labels", po::value(&labels_file), "ground-truth label file (default: the frame's label_2)")(
      "models,m", po::value(&models_dir),
      "folder of *.v3dmodel files, one model file, or a vote3deep_train run folder (its best "
      "model) (default: bundled)")(
      "classes", po::value(&classes),
      "classes to detect, e.g. Car,Pedestrian (default: every class the models folder holds)")(
      "output,o", po::value(&prefix),
      "output prefix: writes PREFIX_bev.png, PREFIX_camera.png (default: the frame id)")(
      "orientations", po::value(&orientations_text), "orientations (default: the models')")(
      "threads,t", po::value(&threads_text), "threads (default: all cores)")(
      "threshold", po::value(&threshold_text),
      "score threshold for every class (default: the models')")(
      "top", po::value(&top_text), "at most this many detections per class (default: all)")(
      "intensity-scale", po::value(&intensity_scale_text)->default_value(intensity_scale_text),
      app::kIntensityScaleHelp)("intensity-constant", po::value(&intensity_constant_text),
                                app::kIntensityConstantHelp)("frame", po::value(&frame),
                                                             "the point cloud");
  app::addRefinementOptions(opts, refine);
  po::positional_options_description pos;
  pos.add("frame", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, opts, pos, vm, {{"--out", "--output", "-o/--output"}}))
    return app::kExitSuccess;
  if (frame.empty()) throw UsageError("no FRAME given");
  const int orientations = app::parseInteger<int>("--orientations", orientations_text, 0, 360);
  const int threads = app::parseThreads("--threads", threads_text);
  const float intensity_scale = app::parseIntensityScale("--intensity-scale", intensity_scale_text);
  const std::optional<float> intensity_constant =
      app::parseIntensityConstant("--intensity-constant", intensity_constant_text);
  if (calib_file.empty()) calib_file = sibling(frame, "calib", ".txt");
  if (image_file.empty()) image_file = sibling(frame, "image_2", ".png");
  if (labels_file.empty()) labels_file = sibling(frame, "label_2", ".txt");
  if (prefix.empty()) prefix = fs::path(frame).stem().string();

  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  CloudLoadStats load;
  {
    app::InputScope scope(frame);
    load = loadPointCloud(frame, *cloud);
    app::requireIntensity(frame, load, *cloud, intensity_constant);
  }
  app::DetectorOptions options;
  options.models_dir = models_dir;
  if (!classes.empty())
    for (const std::string& c : app::parseNameList("--classes", classes)) options.classes.insert(c);
  options.orientations = orientations;
  options.threads = threads;
  options.intensity_scale = intensity_scale;
  app::setRefinementOptions(options, vm, refine);
  if (!threshold_text.empty()) options.threshold = app::parseReal("--threshold", threshold_text);
  const std::vector<Model> models = app::loadDetectorModels(options);
  std::optional<KittiCalibration> calib;
  if (!calib_file.empty()) calib = KittiCalibration::load(calib_file);
  std::vector<KittiObject> labels;
  if (!labels_file.empty()) labels = readKittiLabels(labels_file);

  Vote3DeepDetector<pcl::PointXYZI> detector;
  app::configureDetector(detector, models, options);
  detector.setIntensityFieldScale(load.intensity_type_scale);
  const int top = app::parseInteger<int>("--top", top_text, 0, 1 << 20);
  // With a calibration: the camera's view in, the --top best of the detections that project
  // into the image out; without one, the --top best of all.
  detector.setInputCloud(cloud);
  std::vector<Detection> dets;
  std::vector<KittiObject> results;
  app::InputNotes notes;
  notes.loaded(frame, load);
  if (calib) {
    CameraFrustumFilter<pcl::PointXYZI> view;
    view.setCalibration(*calib);
    view.setInputCloud(cloud);
    auto in_view = std::make_shared<pcl::Indices>();
    view.filter(*in_view);
    notes.check(frame, *cloud, in_view.get(), detector, load.has_intensity);
    detector.setIndices(in_view);
    std::vector<Detection> all;
    detector.detect(all);
    results = toKittiResults(all, *calib, kKittiImageWidth, kKittiImageHeight, top, &dets);
  } else {
    notes.check(frame, *cloud, nullptr, detector, load.has_intensity);
    detector.setMaxDetectionsPerClass(top);
    detector.detect(dets);
  }
  notes.intensity(frame, detector);
  const DetectionTiming& t = detector.getLastTiming();

  std::printf("%s: %zu points (%zu after cropping), %zu detections in %.1f ms (%d orientations)\n",
              frame.c_str(), cloud->size(), t.input_points, dets.size(), t.total_ms,
              detector.orientationBins().count());
  std::printf("%-11s %7s  %8s %8s %7s  %6s %6s %6s  %7s\n", "class", "score", "x", "y", "z", "l",
              "w", "h", "yaw");
  for (const Detection& d : dets) {
    const Eigen::Vector3f c = d.box.center();
    std::printf("%-11s %7.3f  %8.2f %8.2f %7.2f  %6.2f %6.2f %6.2f  %7.3f\n", d.class_name.c_str(),
                d.score, c.x(), c.y(), c.z(), d.box.length, d.box.width, d.box.height, d.box.yaw);
  }

  // Bird's eye view: ground truth thin, detections thick, both in their class colour.
  BirdEyeViewOptions bo;
  bo.draw_labels = false;
  if (calib) {  // the camera's view: forward only
    bo.x_min = 0;
    bo.x_max = 70;
    bo.y_min = -35;
    bo.y_max = 35;
  }
  BirdEyeView bev(bo);
  std::vector<BevBox> boxes;
  if (calib) boxes = bev.boxesFromLabels(labels, *calib);
  for (BevBox& b : boxes) b.ground_truth = true;  // label_2 lines, even with a score field
  for (const Detection& d : dets) boxes.push_back(BevBox{d.box, d.class_name, false});
  RgbImage image = bev.render(*cloud, boxes, fs::path(frame).stem().string());
  const std::string bev_path = prefix + "_bev.png";
  image.savePng(bev_path);
  std::printf("wrote %s\n", bev_path.c_str());

  if (calib && !image_file.empty()) {
    RgbImage cam = RgbImage::loadPng(image_file);
    for (const KittiObject& l : labels)
      if (!l.isDontCare() && l.length > 0)
        drawBoxOnCameraImage(cam, l, *calib, BirdEyeView::labelColour(l.type), 1);
    for (const KittiObject& r : results)
      drawBoxOnCameraImage(cam, r, *calib, BirdEyeView::labelColour(r.type), 2);
    std::vector<LegendEntry> key = bev.legend(boxes);
    key.pop_back();  // the sensor is not in the camera image
    drawLegend(cam, key, std::max(1, cam.width() / 600));
    const std::string cam_path = prefix + "_camera.png";
    cam.savePng(cam_path);
    std::printf("wrote %s\n", cam_path.c_str());
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_demo", argc, argv, body); }
