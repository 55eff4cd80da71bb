// vote3deep_detect: batch detection -- point clouds in, one result file per frame out.
//
//   vote3deep_detect INPUT... -o DIR [--format kitti|json] [-m DIR] [-c DIR|FILE]
//                    [--classes Car,Pedestrian,Cyclist] [--orientations N] [-t T]
//                    [--stats FILE] [--overwrite] [--shard K/N]
//
// INPUT: .bin / .pcd / .ply files and folders of them (a KITTI folder's velodyne/ is read too).
// Frames are identified by file stem; results go to DIR/<id>.txt (--format kitti: KITTI's 16
// fields with score, camera frame; without --calib in KITTI's axes without a calibration) or
// DIR/<id>.json (--format json: sensor-frame boxes, detection/detection_json.h), written
// atomically.  Frames whose result file exists are skipped unless --overwrite, so an interrupted
// batch resumes where it stopped.  --shard K/N takes every N-th frame from offset K (frames
// sorted by id), so GNU parallel or a Slurm array can split a folder with no coordination.
// A frame that fails is named with the reason and skipped; the exit status is then 3.
//
// Each frame goes camera view (CameraFrustumFilter, with --calib) -> Vote3DeepDetector (sensor
// frame) -> KITTI result lines (kitti/kitti_results.h) or sensor-frame JSON.
#include <algorithm>
#include <array>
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
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "detector_options.h"
#include "input_notes.h"
#include "intensity_options.h"
#include "model_directory.h"
#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/detection/detection_json.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/kitti/kitti_results.h"
#include "process_memory.h"
#include "usable_points_warning.h"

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

/// The command line, parsed and checked.  The detector's options (detector_options.h) keep the
/// refinement lists as given, because their check needs the loaded models.
struct Options {
  std::vector<std::string> inputs;
  std::string output, calib, stats_file;
  bool json = false;  ///< --format json
  int shard_k = 0, shard_n = 1;
  app::DetectorOptions det;
  std::optional<float> intensity_constant;
  bool overwrite = false;
};

/// "(default XMIN,...,ZMAX)" of the detector's crop volume, for --help.
std::string cropHelp(const Vote3DeepDetector<pcl::PointXYZI>& detector) {
  std::string help =
      "crop volume in the sensor frame in metres, --crop=XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (default ";
  Eigen::Vector3f lo, hi;
  detector.getCropBox(lo, hi);
  for (int a = 0; a < 6; ++a) {
    char v[32];
    std::snprintf(v, sizeof(v), "%s%g", a ? "," : "", a < 3 ? lo[a] : hi[a - 3]);
    help += v;
  }
  return help + ")";
}

/// Parses the command line; nullopt after --help.  Throws UsageError.
std::optional<Options> parseOptions(int argc, char** argv, const std::string& crop_help) {
  Options o;
  std::string classes, shard, orientations_text = "0", threads_text = "0", nms_text,
                              nms_measure = "bev", threshold_text, format = "kitti", crop,
                              intensity_scale_text = "auto", intensity_constant_text;
  std::vector<std::string> score_search_text;
  po::options_description opts("vote3deep_detect INPUT... --output DIR [options]");
  opts.add_options()("help,h", "this help")("output,o", po::value(&o.output),
                                            "folder for the result files (<id>.txt or <id>.json)")(
      "format", po::value(&format)->default_value(format),
      "kitti: KITTI result lines (camera frame; needs --calib for KITTI's own frame, else "
      "KITTI's axes without a calibration: x = -y_sensor, y = -z_sensor, z = x_sensor, 2D box "
      "0); json: sensor-frame boxes (x forward, y left, z up), class, score")(
      "models,m", po::value(&o.det.models_dir),
      "folder of *.v3dmodel files (one per class), one model file, or a vote3deep_train run "
      "folder (its best model) (default: the bundled models)")(
      "calib,c", po::value(&o.calib),
      "KITTI calib folder (calib/<id>.txt) or one calib file for all frames: crops to the "
      "camera's view, fills 2D boxes, drops detections outside the image")(
      "classes", po::value(&classes),
      "classes to detect, e.g. Car,Pedestrian (default: every class the models folder holds)")(
      "orientations", po::value(&orientations_text),
      "orientations N over 180 degrees (default: the models')")(
      "threads,t", po::value(&threads_text), "threads (default: all cores)")(
      "crop", po::value(&crop), crop_help.c_str())(
      "stats", po::value(&o.stats_file), "JSON file: per-frame timing, cells, sparsity, memory")(
      "overwrite", po::bool_switch(&o.overwrite), "redo frames whose result file exists")(
      "shard", po::value(&shard), "K/N: only every N-th frame from offset K")(
      "nms-overlap", po::value(&nms_text),
      "NMS: maximum overlap of kept boxes (default: the models')")(
      "nms", po::value(&nms_measure)->default_value(nms_measure),
      "NMS overlap measure: bev (rotated ground-plane IoU) or 3d (rotated 3D IoU)")(
      "threshold", po::value(&threshold_text),
      "score threshold for every class (default: each model's)")(
      "score-search", po::value(&score_search_text)->composing(), app::kScoreSearchHelp)(
      "intensity-scale", po::value(&intensity_scale_text)->default_value(intensity_scale_text),
      app::kIntensityScaleHelp)("intensity-constant", po::value(&intensity_constant_text),
                                app::kIntensityConstantHelp)("input", po::value(&o.inputs),
                                                             "clouds and folders");
  app::RefinementOptions refine;
  app::addRefinementOptions(opts, refine);
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, opts, pos, vm)) return std::nullopt;
  app::setRefinementOptions(o.det, vm, refine);
  if (o.inputs.empty()) throw UsageError("no INPUT given");
  if (o.output.empty()) throw UsageError("-o/--output DIR is required");
  if (format != "kitti" && format != "json")
    throw UsageError("--format '" + format + "' is neither kitti nor json");
  o.json = format == "json";
  o.det.orientations = app::parseInteger<int>("--orientations", orientations_text, 0, 360);
  o.det.threads = app::parseThreads("--threads", threads_text);
  o.det.intensity_scale = app::parseIntensityScale("--intensity-scale", intensity_scale_text);
  o.intensity_constant =
      app::parseIntensityConstant("--intensity-constant", intensity_constant_text);
  if (!shard.empty()) {
    const auto slash = shard.find('/');
    if (slash == std::string::npos) throw UsageError("--shard '" + shard + "' is not K/N");
    o.shard_n = app::parseInteger<int>("--shard", shard.substr(slash + 1), 1, 1 << 30);
    o.shard_k = app::parseInteger<int>("--shard", shard.substr(0, slash), 0, o.shard_n - 1);
  }
  if (!classes.empty())
    for (const std::string& c : app::parseNameList("--classes", classes)) o.det.classes.insert(c);
  if (!crop.empty()) {
    const std::vector<double> c = app::parseCrop("--crop", crop);
    o.det.crop = std::array<double, 6>{c[0], c[1], c[2], c[3], c[4], c[5]};
  }
  if (nms_measure != "bev" && nms_measure != "3d")
    throw UsageError("--nms '" + nms_measure + "' is neither bev nor 3d");
  o.det.nms_measure = nms_measure == "bev" ? NmsOverlap::kBev : NmsOverlap::k3d;
  if (!nms_text.empty()) o.det.nms_overlap = app::parseReal("--nms-overlap", nms_text, 0, 1);
  if (!threshold_text.empty()) o.det.threshold = app::parseReal("--threshold", threshold_text);
  for (const std::string& s : score_search_text)
    app::parseScoreSearch("--score-search", s, o.det.score_search);
  return o;
}

/// --calib: one calibration for every frame, a folder of calib/<id>.txt, or none.
class CalibrationSource {
 public:
  explicit CalibrationSource(const std::string& calib) {
    if (calib.empty()) return;
    std::error_code ec;
    if (fs::is_directory(calib, ec))
      dir_ = calib;
    else
      one_ = KittiCalibration::load(calib);
  }
  /// The frame's calibration (nullopt without --calib).  Throws IoError for a missing or bad
  /// file.
  std::optional<KittiCalibration> forFrame(const std::string& id) const {
    if (one_ || dir_.empty()) return one_;
    const std::string path = (fs::path(dir_) / (id + ".txt")).string();
    std::error_code ec;
    if (!fs::exists(path, ec)) throw IoError(path, "no calibration file for frame " + id);
    return KittiCalibration::load(path);
  }

 private:
  std::optional<KittiCalibration> one_;
  std::string dir_;
};

/// One frame through the pipeline: the camera's view (with a calibration), the detector, the
/// KITTI result lines (outside the image dropped; without a calibration the sensor boxes in
/// KITTI's axes).  Returns the lines; `detections` are the sensor-frame detections behind them
/// (with a calibration only those in the image), `view_ms` the camera-view filter's time.
/// `notes` gets the input checks before and the intensity scale chosen after.
std::vector<KittiObject> detectFrame(Vote3DeepDetector<pcl::PointXYZI>& detector,
                                     const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& cloud,
                                     const CloudLoadStats& load,
                                     const std::optional<KittiCalibration>& calib,
                                     std::vector<Detection>& detections, double& view_ms,
                                     const std::string& path, app::InputNotes& notes) {
  const auto t0 = std::chrono::steady_clock::now();
  auto in_view = std::make_shared<pcl::Indices>();
  if (calib) {
    CameraFrustumFilter<pcl::PointXYZI> view;
    view.setCalibration(*calib);
    view.setInputCloud(cloud);
    view.filter(*in_view);
  } else {
    in_view->resize(cloud->size());
    std::iota(in_view->begin(), in_view->end(), 0);
  }
  view_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  notes.loaded(path, load);
  notes.check(path, *cloud, in_view.get(), detector, load.has_intensity);
  detector.setInputCloud(cloud);
  detector.setIndices(in_view);
  detector.setIntensityFieldScale(load.intensity_type_scale);
  if (!calib) {
    detector.detect(detections);
    notes.intensity(path, detector);
    return toUncalibratedKittiResults(detections);
  }
  std::vector<Detection> all;
  detector.detect(all);
  notes.intensity(path, detector);
  return toKittiResults(all, *calib, kKittiImageWidth, kKittiImageHeight, 0, &detections);
}

/// The --stats record of one frame.
nlohmann::json frameStats(const std::string& id, const CloudLoadStats& load, std::size_t points,
                          std::size_t detections, double view_ms, const DetectionTiming& t) {
  nlohmann::json fj = {{"id", id},
                       {"points", points},
                       {"intensity_range", {load.intensity_min, load.intensity_max}},
                       {"points_after_crop", t.input_points},
                       {"occupied_cells", t.occupied_cells},
                       {"candidates", t.candidates},
                       {"detections", detections},
                       {"total_ms", t.total_ms},
                       {"camera_view_ms", view_ms},
                       {"crop_ms", t.crop_ms},
                       {"features_ms", t.features_ms},
                       {"shared_first_layer_ms", t.shared_first_layer_ms},
                       {"nms_ms", t.nms_ms},
                       {"peak_rss_mib", app::peakRssMiB()}};
  for (const auto& [cls, ms] : t.class_ms) {
    fj["class_ms"][cls] = ms;
    nlohmann::json layers = nlohmann::json::array();
    for (const LayerStats& ls : t.layer_stats.at(cls))
      layers.push_back({{"cells_in", ls.cells_in},
                        {"cells_out", ls.cells_out},
                        {"cells_voted", ls.cells_voted},
                        {"fraction_nonzero", ls.fraction_nonzero}});
    fj["layers"][cls] = layers;
  }
  return fj;
}

/// What the batch did, for the summary and --stats.
struct BatchTally {
  std::size_t done = 0, skipped = 0, detections = 0;
  RunningStat total_ms;
  std::map<std::string, RunningStat> class_ms;
  nlohmann::json frames = nlohmann::json::array();
  double rss_start = 0, rss_end = 0;
};

void printSummary(const BatchTally& b, std::size_t failed) {
  std::printf("frames: %zu detected, %zu skipped (result exists), %zu failed; %zu detections\n",
              b.done, b.skipped, failed, b.detections);
  if (b.done == 0) return;
  std::printf("time per frame (ms, mean +- std):\n");
  std::printf("  %-12s %s\n", "total", fmtMs(b.total_ms).c_str());
  for (const auto& [cls, s] : b.class_ms)
    std::printf("  %-12s %s  (network, summed over orientations)\n", cls.c_str(), fmtMs(s).c_str());
  std::printf("peak resident memory: %.0f MiB at start, %.0f MiB at end\n", b.rss_start, b.rss_end);
}

void writeStats(const std::string& path, const BatchTally& b, std::size_t failed,
                const Vote3DeepDetector<pcl::PointXYZI>& detector, int threads) {
  nlohmann::json summary = {{"frames", b.done},
                            {"skipped", b.skipped},
                            {"failed", failed},
                            {"detections", b.detections},
                            {"orientations", detector.orientationBins().count()},
                            {"refine_heading", detector.getHeadingRefinement()},
                            {"principal_axis_heading", detector.getPrincipalAxisHeading()},
                            {"refine_centre", detector.getCentreRefinement()},
                            {"refine_box", detector.getBoxFit()},
                            {"threads", threads},
                            {"total_ms_mean", b.total_ms.mean()},
                            {"total_ms_std", b.total_ms.stddev()},
                            {"total_ms_median", b.total_ms.median()},
                            {"peak_rss_mib_start", b.rss_start},
                            {"peak_rss_mib_end", b.rss_end}};
  for (const auto& [cls, s] : b.class_ms) {
    summary["class_ms_mean"][cls] = s.mean();
    summary["class_ms_std"][cls] = s.stddev();
  }
  writeWholeFileAtomic(path, nlohmann::json{{"frames", b.frames}, {"summary", summary}}.dump(1));
}

/// The frames of shard K/N (every N-th from offset K).
std::vector<Frame> shardFrames(const std::vector<Frame>& frames, int k, int n) {
  std::vector<Frame> mine;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(n)) == k) mine.push_back(frames[i]);
  return mine;
}

/// The frame's result file: DIR/<id>.txt, or DIR/<id>.json with --format json.
std::string resultPath(const Options& opt, const Frame& f) {
  return (fs::path(opt.output) / (f.id + (opt.json ? ".json" : ".txt"))).string();
}

/// No output may overwrite an input (a cloud, the calibration, a folder given).
void refuseOutputsOverInputs(const Options& opt, const std::vector<Frame>& frames,
                             const std::vector<Frame>& mine) {
  std::vector<std::string> input_paths = opt.inputs;
  for (const Frame& f : frames) input_paths.push_back(f.path);
  if (!opt.stats_file.empty()) app::refuseOutputOverInput("--stats", opt.stats_file, input_paths);
  if (!opt.calib.empty()) input_paths.push_back(opt.calib);
  for (const Frame& f : mine)
    app::refuseOutputOverInput("--output", resultPath(opt, f), input_paths);
}

/// Whether the frame's result file exists and parses (then it is skipped); a damaged one is
/// named and redone.
bool resultExists(const std::string& path, bool json) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    if (json)
      readDetectionFrame(path);
    else
      readKittiResults(path);  // an empty file is a valid 0-detection result
    return true;
  } catch (const IoError& e) {
    app::printWarning(std::string(e.what()) + ": the result does not parse, frame redone");
    return false;
  }
}

int body(int argc, char** argv) {
  Vote3DeepDetector<pcl::PointXYZI> detector;
  const std::optional<Options> parsed = parseOptions(argc, argv, cropHelp(detector));
  if (!parsed) return app::kExitSuccess;
  const Options& opt = *parsed;

  const std::vector<Model> models = app::loadDetectorModels(opt.det);
  app::configureDetector(detector, models, opt.det);
  const CalibrationSource calibs(opt.calib);

  std::vector<UnreadableEntry> unreadable;
  const std::vector<Frame> frames = listFrames(opt.inputs, unreadable);
  const std::vector<Frame> mine = shardFrames(frames, opt.shard_k, opt.shard_n);
  refuseOutputsOverInputs(opt, frames, mine);
  std::error_code ec;
  fs::create_directories(opt.output, ec);
  if (!fs::is_directory(opt.output, ec))
    throw IoError(opt.output, "cannot create the output folder");
  // A folder that cannot be written (read-only, full) is said once, before any frame is read.
  try {
    const std::string probe = (fs::path(opt.output) / ".vote3deep_write_probe").string();
    writeWholeFileAtomic(probe, "");
    fs::remove(probe, ec);
  } catch (const IoError& e) {
    throw IoError(opt.output, std::string("could not be written: ") + e.what());
  }

  std::cerr << "vote3deep_detect: " << mine.size() << " frames";
  if (opt.shard_n > 1)
    std::cerr << " (shard " << opt.shard_k << "/" << opt.shard_n << " of " << frames.size() << ")";
  std::cerr << ", classes";
  for (const Model& m : models) std::cerr << " " << m.metadata.class_name;
  std::cerr << ", " << detector.orientationBins().count() << " orientations\n";
  if (!opt.json && opt.calib.empty())
    app::printWarning(
        "no --calib: the KITTI result lines are in KITTI's axes without a calibration "
        "(x = -y_sensor, y = -z_sensor, z = x_sensor, 2D box 0); --format json writes "
        "sensor-frame boxes");

  app::BatchFailures failures;
  std::size_t write_failures = 0;
  std::string first_write_failure;
  for (const UnreadableEntry& u : unreadable) failures.fail(u.path, u.message);
  BatchTally tally;
  app::InputNotes notes;
  tally.rss_start = app::peakRssMiB();
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const Frame& f = mine[i];
    const std::string out_path = resultPath(opt, f);
    char line[160];
    std::snprintf(line, sizeof(line), "[%zu/%zu] %s", i + 1, mine.size(), f.id.c_str());
    app::progressLine(line);
    if (!opt.overwrite && resultExists(out_path, opt.json)) {
      ++tally.skipped;
      continue;
    }
    try {
      app::InputScope scope(f.path);
      const CloudLoadStats load = loadPointCloud(f.path, *cloud);
      app::requireIntensity(f.path, load, *cloud, opt.intensity_constant);
      const std::optional<KittiCalibration> calib = calibs.forFrame(f.id);
      std::vector<Detection> dets;
      double view_ms = 0;
      const std::vector<KittiObject> lines =
          detectFrame(detector, cloud, load, calib, dets, view_ms, f.path, notes);
      const DetectionTiming& t = detector.getLastTiming();
      const std::size_t remain = t.input_points;
      if (const std::optional<std::string> w =
              app::usablePointsWarning(load.points_read, load.points_dropped,
                                       cloud->size() - remain, remain, calib.has_value()))
        app::printWarning(f.path + ": " + *w);
      try {
        if (opt.json) {
          writeDetectionFrame(out_path, DetectionFrame{f.id, dets});
        } else {
          std::string text;
          for (const KittiObject& o : lines) text += formatKittiLabelLine(o) + '\n';
          writeWholeFileAtomic(out_path, text);
        }
      } catch (const IoError& e) {
        // Named as a write failure: "could not be read" would send the user to the input.
        ++write_failures;
        const std::string what = std::string("could not be written: ") + e.what();
        if (first_write_failure.empty()) first_write_failure = what;
        failures.fail(out_path, what);
        continue;
      }
      tally.total_ms.add(t.total_ms + view_ms);
      for (const auto& [cls, ms] : t.class_ms) tally.class_ms[cls].add(ms);
      tally.frames.push_back(frameStats(f.id, load, cloud->size(), dets.size(), view_ms, t));
      tally.detections += dets.size();
      ++tally.done;
    } catch (const std::exception& e) {
      failures.fail(f.path, e);
    }
  }
  app::endProgressLine();
  tally.rss_end = app::peakRssMiB();
  const std::size_t total = mine.size() + unreadable.size();
  if (total > 0 && failures.count() == total && write_failures > 0)
    throw std::runtime_error("none of the " + std::to_string(total) +
                             " results could be written (" + first_write_failure + ")");
  if (total > 0 && failures.count() == total)
    throw std::runtime_error("none of the " + std::to_string(total) +
                             " frames could be read; nothing written");

  printSummary(tally, failures.count());
  if (!opt.stats_file.empty())
    writeStats(opt.stats_file, tally, failures.count(), detector, opt.det.threads);
  return failures.finish(total, "frames");
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_detect", argc, argv, body); }
