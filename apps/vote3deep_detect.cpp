// vote3deep_detect: batch detection -- point clouds in, one result file per frame out.
//
//   vote3deep_detect INPUT... -o DIR [--format kitti|json] [-m DIR] [-c DIR|FILE]
//                    [--classes Car,Pedestrian,Cyclist] [--orientations N] [-t T]
//                    [--stats FILE] [--overwrite] [--shard K/N]
//
// INPUT: .bin / .pcd / .ply files and folders of them (a KITTI folder's velodyne/ is read too).
// Frames are identified by file stem; results go to DIR/<id>.txt (--format kitti: KITTI's 16
// fields with score, camera frame; without --calib in KITTI's axes without a calibration) or
// DIR/<id>.json (--format json: sensor-frame boxes, io/detection_json.h), written
// atomically.  Frames whose result file exists are skipped unless --overwrite, so an interrupted
// batch resumes where it stopped.  --shard K/N takes every N-th frame from offset K (frames
// sorted by id), so GNU parallel or a Slurm array can split a folder with no coordination.
// A frame that fails is named with the reason and skipped; the exit status is then 3.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "intensity_options.h"
#include "model_directory.h"
#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/geometry/median.h"
#include "pcl_vote3deep/io/detection_json.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/frame_source.h"
#include "pcl_vote3deep/io/kitti_box.h"
#include "pcl_vote3deep/io/kitti_label.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "process_memory.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace pcl_vote3deep;
using pcl_vote3deep::app::UsageError;

namespace {

struct Frame {
  std::string id, path;
};

bool isCloudFile(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".bin" || e == ".pcd" || e == ".ply";
}

/// Every cloud named by the inputs, sorted by id; duplicate ids are a usage error.  Folder
/// entries that cannot be read (link loops, dangling links) go to `unreadable`.
std::vector<Frame> listFrames(const std::vector<std::string>& inputs,
                              std::vector<UnreadableEntry>& unreadable) {
  std::map<std::string, std::string> by_id;
  auto add = [&](const std::string& id, const std::string& path) {
    const auto [it, fresh] = by_id.emplace(id, path);
    if (!fresh && it->second != path)
      throw UsageError("two inputs have the frame id '" + id + "' (" + it->second + ", " + path +
                       "): their results would overwrite each other");
  };
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      FrameSource src(in);  // throws IoError for a folder without clouds
      for (const std::string& id : src.ids()) add(id, src.cloudPath(id));
      unreadable.insert(unreadable.end(), src.unreadableEntries().begin(),
                        src.unreadableEntries().end());
    } else if (fs::exists(in, ec)) {
      if (!isCloudFile(in)) throw IoError(in, "not a point cloud (.bin, .pcd or .ply expected)");
      add(fs::path(in).stem().string(), in);
    } else {
      const std::string reason = missingPathReason(in);
      throw IoError(in, reason == "does not exist" ? "no such file or folder" : reason);
    }
  }
  std::vector<Frame> out;
  for (const auto& [id, path] : by_id) out.push_back(Frame{id, path});
  return out;
}

struct RunningStat {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  }
  double stddev() const {
    if (v.size() < 2) return 0;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  }
  double median() const { return medianElement(v); }
};

std::string fmtMs(const RunningStat& s) {
  char b[96];
  std::snprintf(b, sizeof(b), "%8.1f +- %6.1f  (median %7.1f)", s.mean(), s.stddev(), s.median());
  return b;
}

int body(int argc, char** argv) {
  std::vector<std::string> inputs, classes_list;
  std::string output, models_dir, calib, classes, stats_file, shard,
      orientations_text = "0", threads_text = "0", nms_text, nms_measure = "bev", threshold_text,
      format = "kitti";
  std::string crop, intensity_scale_text = "1", intensity_constant_text;
  Vote3DeepDetector<pcl::PointXYZI> detector;
  std::string crop_help =
      "crop volume in the sensor frame in metres, --crop=XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (default ";
  {
    Eigen::Vector3f lo, hi;
    detector.getCropBox(lo, hi);
    for (int a = 0; a < 6; ++a) {
      char v[32];
      std::snprintf(v, sizeof(v), "%s%g", a ? "," : "", a < 3 ? lo[a] : hi[a - 3]);
      crop_help += v;
    }
    crop_help += ")";
  }
  bool overwrite = false;
  std::string refine_heading = app::joinNames(defaultHeadingRefinementClasses());
  std::string refine_centre = app::joinNames(defaultCentreRefinementClasses());
  po::options_description opts("vote3deep_detect INPUT... --output DIR [options]");
  opts.add_options()("help,h", "this help")("output,o", po::value(&output),
                                            "folder for the result files (<id>.txt or <id>.json)")(
      "format", po::value(&format)->default_value(format),
      "kitti: KITTI result lines (camera frame; needs --calib for KITTI's own frame, else "
      "KITTI's axes without a calibration: x = -y_sensor, y = -z_sensor, z = x_sensor, 2D box "
      "0); json: sensor-frame boxes (x forward, y left, z up), class, score")(
      "models,m", po::value(&models_dir),
      "folder of *.v3dmodel files (default: the bundled models)")(
      "calib,c", po::value(&calib),
      "KITTI calib folder (calib/<id>.txt) or one calib file for all frames: crops to the "
      "camera's view, fills 2D boxes, drops detections outside the image")(
      "classes", po::value(&classes),
      "classes to detect, e.g. Car,Pedestrian (default: every class the models folder holds)")(
      "orientations", po::value(&orientations_text),
      "orientations N over 180 degrees (default: the models')")(
      "threads,t", po::value(&threads_text), "threads (default: all cores)")(
      "crop", po::value(&crop), crop_help.c_str())(
      "stats", po::value(&stats_file), "JSON file: per-frame timing, cells, sparsity, memory")(
      "overwrite", po::bool_switch(&overwrite), "redo frames whose result file exists")(
      "refine-heading", po::value(&refine_heading)->default_value(refine_heading),
      "classes whose headings are fitted to their points within their orientation bin, or "
      "'none' for the paper's bin headings (README: heading refinement)")(
      "refine-centre", po::value(&refine_centre)->default_value(refine_centre),
      "classes whose centres are moved across the line of sight onto their points, or 'none' "
      "for the paper's score-cell centres (README: centre refinement)")(
      "shard", po::value(&shard), "K/N: only every N-th frame from offset K")(
      "nms-overlap", po::value(&nms_text),
      "NMS: maximum overlap of kept boxes (default: the models')")(
      "nms", po::value(&nms_measure)->default_value(nms_measure),
      "NMS overlap measure: bev (rotated ground-plane IoU) or 3d (rotated 3D IoU)")(
      "threshold", po::value(&threshold_text),
      "score threshold for every class (default: each model's)")(
      "intensity-scale", po::value(&intensity_scale_text)->default_value(intensity_scale_text),
      app::kIntensityScaleHelp)("intensity-constant", po::value(&intensity_constant_text),
                                app::kIntensityConstantHelp)("input", po::value(&inputs),
                                                             "clouds and folders");
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, opts, pos, vm)) return app::kExitSuccess;
  if (inputs.empty()) throw UsageError("no INPUT given");
  if (output.empty()) throw UsageError("-o/--output DIR is required");
  if (format != "kitti" && format != "json")
    throw UsageError("--format '" + format + "' is neither kitti nor json");
  const bool json = format == "json";
  const int orientations = app::parseInteger<int>("--orientations", orientations_text, 0, 360);
  const int threads = app::parseThreads("--threads", threads_text);
  const float intensity_scale = app::parseIntensityScale("--intensity-scale", intensity_scale_text);
  const std::optional<float> intensity_constant =
      app::parseIntensityConstant("--intensity-constant", intensity_constant_text);
  int shard_k = 0, shard_n = 1;
  if (!shard.empty()) {
    const auto slash = shard.find('/');
    if (slash == std::string::npos) throw UsageError("--shard '" + shard + "' is not K/N");
    shard_n = app::parseInteger<int>("--shard", shard.substr(slash + 1), 1, 1 << 30);
    shard_k = app::parseInteger<int>("--shard", shard.substr(0, slash), 0, shard_n - 1);
  }
  std::set<std::string> wanted;
  if (!classes.empty())
    for (const std::string& c : app::parseNameList("--classes", classes)) wanted.insert(c);

  // Models.
  if (models_dir.empty()) models_dir = bundledModelDirectory();
  std::vector<Model> models;
  {
    app::InputScope scope(models_dir);
    models = app::loadModelDirectory(models_dir, wanted);
  }
  detector.setModels(models);
  detector.setNumOrientations(orientations);
  detector.setNumThreads(threads);
  detector.setIntensityScale(intensity_scale);
  app::applyRefinementOptions(detector, vm, refine_heading, refine_centre, models);
  if (!crop.empty()) {
    const std::vector<double> c = app::parseCrop("--crop", crop);
    detector.setCropBox(Eigen::Vector3d(c[0], c[1], c[2]).cast<float>(),
                        Eigen::Vector3d(c[3], c[4], c[5]).cast<float>());
  }
  if (nms_measure != "bev" && nms_measure != "3d")
    throw UsageError("--nms '" + nms_measure + "' is neither bev nor 3d");
  const double nms_overlap = nms_text.empty() ? models.front().metadata.nms_overlap
                                              : app::parseReal("--nms-overlap", nms_text, 0, 1);
  detector.setNmsOverlap(nms_overlap, nms_measure == "bev" ? NmsOverlap::kBev : NmsOverlap::k3d);
  if (!threshold_text.empty()) {
    const double t = app::parseReal("--threshold", threshold_text);
    for (const Model& m : models)
      detector.setScoreThreshold(m.metadata.class_name, static_cast<float>(t));
  }

  // Calibration.
  std::optional<KittiCalibration> one_calib;
  std::string calib_dir;
  if (!calib.empty()) {
    std::error_code ec;
    if (fs::is_directory(calib, ec))
      calib_dir = calib;
    else
      one_calib = KittiCalibration::load(calib);
  }

  // Frames of this shard.
  std::vector<UnreadableEntry> unreadable;
  std::vector<Frame> frames = listFrames(inputs, unreadable);
  std::vector<Frame> mine;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(shard_n)) == shard_k)
      mine.push_back(frames[i]);
  // No output may overwrite an input.
  {
    std::vector<std::string> input_paths = inputs;
    for (const Frame& f : frames) input_paths.push_back(f.path);
    if (!stats_file.empty()) app::refuseOutputOverInput("--stats", stats_file, input_paths);
    if (!calib.empty()) input_paths.push_back(calib);
    for (const Frame& f : mine)
      app::refuseOutputOverInput("--output", (fs::path(output) / (f.id + ".txt")).string(),
                                 input_paths);
  }
  std::error_code ec;
  fs::create_directories(output, ec);
  if (!fs::is_directory(output, ec)) throw IoError(output, "cannot create the output folder");

  std::cerr << "vote3deep_detect: " << mine.size() << " frames";
  if (shard_n > 1)
    std::cerr << " (shard " << shard_k << "/" << shard_n << " of " << frames.size() << ")";
  std::cerr << ", classes";
  for (const Model& m : models) std::cerr << " " << m.metadata.class_name;
  std::cerr << ", " << detector.orientationBins().count() << " orientations\n";
  if (!json && calib.empty())
    app::printWarning(
        "no --calib: the KITTI result lines are in KITTI's axes without a calibration "
        "(x = -y_sensor, y = -z_sensor, z = x_sensor, 2D box 0); --format json writes "
        "sensor-frame boxes");

  const KittiCalibration uncalibrated = app::axisSwapCalibration();
  app::BatchFailures failures;
  for (const UnreadableEntry& u : unreadable) failures.fail(u.path, u.message);
  RunningStat total_ms;
  std::map<std::string, RunningStat> class_ms;
  nlohmann::json stats_frames = nlohmann::json::array();
  std::size_t done = 0, skipped = 0, detections_total = 0;
  const double rss_start = app::peakRssMiB();
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const Frame& f = mine[i];
    const std::string out_path = (fs::path(output) / (f.id + (json ? ".json" : ".txt"))).string();
    char line[160];
    std::snprintf(line, sizeof(line), "[%zu/%zu] %s", i + 1, mine.size(), f.id.c_str());
    app::progressLine(line);
    if (!overwrite && fs::exists(out_path, ec)) {
      try {
        readKittiResults(out_path);  // an empty file is a valid 0-detection result
        ++skipped;
        continue;
      } catch (const IoError& e) {
        app::printWarning(std::string(e.what()) + ": the result does not parse, frame redone");
      }
    }
    try {
      app::InputScope scope(f.path);
      const CloudLoadStats load = loadPointCloud(f.path, *cloud);
      app::requireIntensity(f.path, load, *cloud, intensity_constant);
      if (one_calib) {
        detector.setCalibration(*one_calib);
      } else if (!calib_dir.empty()) {
        const std::string cp = (fs::path(calib_dir) / (f.id + ".txt")).string();
        if (!fs::exists(cp, ec)) throw IoError(cp, "no calibration file for frame " + f.id);
        detector.setCalibration(KittiCalibration::load(cp));
      }
      detector.setInputCloud(cloud);
      std::vector<Detection> dets;
      detector.detect(dets);
      const std::size_t remain = detector.getLastTiming().input_points;
      if (remain == 0 || 10 * remain < load.points_read)
        app::printWarning(f.path + ": " + std::to_string(load.points_read) + " points read, " +
                          std::to_string(load.points_dropped) + " dropped (not finite), " +
                          std::to_string(cloud->size() - remain) + " outside the crop volume" +
                          (calib.empty() ? "" : " or the camera's view") + ", " +
                          std::to_string(remain) + " remain");
      std::vector<KittiObject> lines;
      for (const Detection& d : dets) {
        if (d.has_camera) {
          lines.push_back(d.camera);
        } else {
          // No calibration: the sensor-frame box in KITTI's camera-style axes.
          KittiObject o = labelFromSensorBox(d.box, d.class_name, uncalibrated);
          o.bbox = Eigen::Vector4f(0, 0, 0, 0);
          o.score = d.score;
          o.has_score = true;
          lines.push_back(o);
        }
      }
      std::string text;
      for (const KittiObject& o : lines) text += formatKittiLabelLine(o) + '\n';
      if (json)
        writeDetectionFrame(out_path, DetectionFrame{f.id, dets});
      else
        writeWholeFileAtomic(out_path, text);
      const DetectionTiming& t = detector.getLastTiming();
      total_ms.add(t.total_ms);
      nlohmann::json fj = {{"id", f.id},
                           {"points", cloud->size()},
                           {"intensity_range", {load.intensity_min, load.intensity_max}},
                           {"points_after_crop", t.input_points},
                           {"occupied_cells", t.occupied_cells},
                           {"candidates", t.candidates},
                           {"detections", dets.size()},
                           {"total_ms", t.total_ms},
                           {"crop_ms", t.crop_ms},
                           {"features_ms", t.features_ms},
                           {"nms_ms", t.nms_ms},
                           {"peak_rss_mib", app::peakRssMiB()}};
      for (const auto& [cls, ms] : t.class_ms) {
        class_ms[cls].add(ms);
        fj["class_ms"][cls] = ms;
        nlohmann::json layers = nlohmann::json::array();
        for (const LayerStats& ls : t.layer_stats.at(cls))
          layers.push_back({{"cells_in", ls.cells_in},
                            {"cells_out", ls.cells_out},
                            {"cells_voted", ls.cells_voted},
                            {"fraction_nonzero", ls.fraction_nonzero}});
        fj["layers"][cls] = layers;
      }
      stats_frames.push_back(fj);
      detections_total += dets.size();
      ++done;
    } catch (const std::exception& e) {
      failures.fail(f.path, e);
    }
  }
  app::endProgressLine();
  const double rss_end = app::peakRssMiB();
  const std::size_t total = mine.size() + unreadable.size();
  if (total > 0 && failures.count() == total)
    throw std::runtime_error("none of the " + std::to_string(total) +
                             " frames could be read; nothing written");

  std::printf("frames: %zu detected, %zu skipped (result exists), %zu failed; %zu detections\n",
              done, skipped, failures.count(), detections_total);
  if (done > 0) {
    std::printf("time per frame (ms, mean +- std):\n");
    std::printf("  %-12s %s\n", "total", fmtMs(total_ms).c_str());
    for (const auto& [cls, s] : class_ms)
      std::printf("  %-12s %s  (network, summed over orientations)\n", cls.c_str(),
                  fmtMs(s).c_str());
    std::printf("peak resident memory: %.0f MiB at start, %.0f MiB at end\n", rss_start, rss_end);
  }
  if (!stats_file.empty()) {
    nlohmann::json summary = {{"frames", done},
                              {"skipped", skipped},
                              {"failed", failures.count()},
                              {"detections", detections_total},
                              {"orientations", detector.orientationBins().count()},
                              {"refine_heading", detector.getHeadingRefinement()},
                              {"refine_centre", detector.getCentreRefinement()},
                              {"threads", threads},
                              {"total_ms_mean", total_ms.mean()},
                              {"total_ms_std", total_ms.stddev()},
                              {"total_ms_median", total_ms.median()},
                              {"peak_rss_mib_start", rss_start},
                              {"peak_rss_mib_end", rss_end}};
    for (const auto& [cls, s] : class_ms) {
      summary["class_ms_mean"][cls] = s.mean();
      summary["class_ms_std"][cls] = s.stddev();
    }
    writeWholeFileAtomic(stats_file,
                         nlohmann::json{{"frames", stats_frames}, {"summary", summary}}.dump(1));
  }
  return failures.finish(total, "frames");
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_detect", argc, argv, body); }
