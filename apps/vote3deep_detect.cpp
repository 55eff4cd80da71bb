// vote3deep_detect: batch detection -- point clouds in, one KITTI result file per frame out.
//
//   vote3deep_detect INPUT... --output DIR [--models DIR] [--calib DIR|FILE]
//                    [--classes Car,Pedestrian,Cyclist] [--orientations N] [--threads T]
//                    [--stats FILE] [--overwrite] [--shard K/N]
//
// INPUT: .bin / .pcd / .ply files and folders of them (a KITTI folder's velodyne/ is read too).
// Frames are identified by file stem; results go to DIR/<id>.txt (16 fields with score), written
// atomically.  Frames whose result file exists are skipped unless --overwrite, so an interrupted
// batch resumes where it stopped.  --shard K/N takes every N-th frame from offset K (frames
// sorted by id), so GNU parallel or a Slurm array can split a folder with no coordination.
// A frame that fails is named with the reason and skipped; the exit status is then 3.
#include <sys/resource.h>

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
#include "model_directory.h"
#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/detection/kitti_results.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/io/camera_frustum_filter.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/frame_source.h"
#include "pcl_vote3deep/io/kitti_label.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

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

/// Every cloud named by the inputs, sorted by id; duplicate ids are a usage error.
std::vector<Frame> listFrames(const std::vector<std::string>& inputs) {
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
    } else if (fs::exists(in, ec)) {
      if (!isCloudFile(in)) throw IoError(in, "not a point cloud (.bin, .pcd or .ply expected)");
      add(fs::path(in).stem().string(), in);
    } else {
      throw IoError(in, "no such file or folder");
    }
  }
  std::vector<Frame> out;
  for (const auto& [id, path] : by_id) out.push_back(Frame{id, path});
  return out;
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: KiB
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
  double median() const {
    if (v.empty()) return 0;
    std::vector<double> c = v;
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    return c[c.size() / 2];
  }
};

std::string fmtMs(const RunningStat& s) {
  char b[96];
  std::snprintf(b, sizeof(b), "%8.1f +- %6.1f  (median %7.1f)", s.mean(), s.stddev(), s.median());
  return b;
}

/// The command line, parsed and checked.
struct Options {
  std::vector<std::string> inputs;
  std::string output, models_dir, calib, stats_file;
  std::set<std::string> classes;
  int orientations = 0, threads = 0, shard_k = 0, shard_n = 1;
  std::vector<std::string> refine_heading, refine_centre;
  std::optional<std::array<double, 6>> crop;
  std::optional<double> nms_overlap, threshold;
  NmsOverlap nms_measure = NmsOverlap::kBev;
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
  std::string classes = "Car,Pedestrian,Cyclist", shard, orientations_text = "0",
              threads_text = "0", nms_text, nms_measure = "bev", threshold_text, crop;
  std::string refine_heading = app::joinNames(defaultHeadingRefinementClasses());
  std::string refine_centre = app::joinNames(defaultCentreRefinementClasses());
  po::options_description opts("vote3deep_detect INPUT... --output DIR [options]");
  opts.add_options()("help,h", "this help")("output,o", po::value(&o.output),
                                            "folder for the KITTI result files (<id>.txt)")(
      "models,m", po::value(&o.models_dir),
      "folder of *.v3dmodel files (default: the bundled models)")(
      "calib,c", po::value(&o.calib),
      "KITTI calib folder (calib/<id>.txt) or one calib file for all frames: crops to the "
      "camera's view, fills 2D boxes, drops detections outside the image")(
      "classes", po::value(&classes)->default_value(classes), "classes to detect")(
      "orientations", po::value(&orientations_text),
      "orientations N over 180 degrees (default: the models')")(
      "threads,t", po::value(&threads_text), "threads (default: all cores)")(
      "crop", po::value(&crop), crop_help.c_str())(
      "stats", po::value(&o.stats_file), "JSON file: per-frame timing, cells, sparsity, memory")(
      "overwrite", po::bool_switch(&o.overwrite), "redo frames whose result file exists")(
      "refine-heading", po::value(&refine_heading)->default_value(refine_heading),
      "classes whose headings are fitted to their points within their orientation bin, or "
      "'none' for the paper's bin headings (docs/detection.md: heading refinement)")(
      "refine-centre", po::value(&refine_centre)->default_value(refine_centre),
      "classes whose centres are moved across the line of sight onto their points, or 'none' "
      "for the paper's score-cell centres (docs/detection.md: centre refinement)")(
      "shard", po::value(&shard), "K/N: only every N-th frame from offset K")(
      "nms-overlap", po::value(&nms_text),
      "NMS: maximum overlap of kept boxes (default: the models')")(
      "nms", po::value(&nms_measure)->default_value(nms_measure),
      "NMS overlap measure: bev (rotated ground-plane IoU) or 3d (rotated 3D IoU)")(
      "threshold", po::value(&threshold_text),
      "score threshold for every class (default: each model's)")("input", po::value(&o.inputs),
                                                                 "clouds and folders");
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, opts, pos, vm)) return std::nullopt;
  if (o.inputs.empty()) throw UsageError("no INPUT given");
  if (o.output.empty()) throw UsageError("--output is required");
  o.orientations = app::parseInteger<int>("--orientations", orientations_text, 0, 360);
  o.threads = app::parseInteger<int>("--threads", threads_text, 0, 1024);
  if (!shard.empty()) {
    const auto slash = shard.find('/');
    if (slash == std::string::npos) throw UsageError("--shard '" + shard + "' is not K/N");
    o.shard_n = app::parseInteger<int>("--shard", shard.substr(slash + 1), 1, 1 << 30);
    o.shard_k = app::parseInteger<int>("--shard", shard.substr(0, slash), 0, o.shard_n - 1);
  }
  for (const std::string& c : app::parseNameList("--classes", classes)) o.classes.insert(c);
  o.refine_heading = app::parseRefinedClasses("--refine-heading", refine_heading);
  o.refine_centre = app::parseRefinedClasses("--refine-centre", refine_centre);
  if (!crop.empty()) {
    const std::vector<double> c = app::parseRealList("--crop", crop);
    if (c.size() != 6)
      throw UsageError("--crop '" + crop + "' is not XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX");
    for (int a = 0; a < 3; ++a)
      if (!(c[a] <= c[a + 3]))
        throw UsageError("--crop '" + crop + "': a minimum exceeds its maximum");
    o.crop = std::array<double, 6>{c[0], c[1], c[2], c[3], c[4], c[5]};
  }
  if (nms_measure != "bev" && nms_measure != "3d")
    throw UsageError("--nms '" + nms_measure + "' is neither bev nor 3d");
  o.nms_measure = nms_measure == "bev" ? NmsOverlap::kBev : NmsOverlap::k3d;
  if (!nms_text.empty()) o.nms_overlap = app::parseReal("--nms-overlap", nms_text, 0, 1);
  if (!threshold_text.empty()) o.threshold = app::parseReal("--threshold", threshold_text);
  return o;
}

/// The detector with `models` and their defaults, overridden by the options that were given.
void configureDetector(Vote3DeepDetector<pcl::PointXYZI>& detector,
                       const std::vector<Model>& models, const Options& o) {
  detector.setModels(models);  // configureFromModels: each model's own defaults
  if (o.orientations > 0) detector.setNumOrientations(o.orientations);
  detector.setNumThreads(o.threads);
  detector.setHeadingRefinement(o.refine_heading);
  detector.setCentreRefinement(o.refine_centre);
  if (o.crop) {
    const std::array<double, 6>& c = *o.crop;
    detector.setCropBox(Eigen::Vector3d(c[0], c[1], c[2]).cast<float>(),
                        Eigen::Vector3d(c[3], c[4], c[5]).cast<float>());
  }
  if (o.nms_overlap) detector.setNmsOverlap(*o.nms_overlap);
  detector.setNmsMeasure(o.nms_measure);
  if (o.threshold)
    for (const Model& m : models)
      detector.setScoreThreshold(m.metadata.class_name, static_cast<float>(*o.threshold));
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
/// KITTI's axes).  Returns the lines; `view_ms` is the camera-view filter's time.
std::vector<KittiObject> detectFrame(Vote3DeepDetector<pcl::PointXYZI>& detector,
                                     const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& cloud,
                                     const std::optional<KittiCalibration>& calib,
                                     std::vector<Detection>& detections, double& view_ms) {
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
  detector.setInputCloud(cloud);
  detector.setIndices(in_view);
  detector.detect(detections);
  return calib ? toKittiResults(detections, *calib) : toUncalibratedKittiResults(detections);
}

/// The --stats record of one frame.
nlohmann::json frameStats(const std::string& id, std::size_t points, std::size_t detections,
                          double view_ms, const DetectionTiming& t) {
  nlohmann::json fj = {{"id", id},
                       {"points", points},
                       {"points_after_crop", t.input_points},
                       {"occupied_cells", t.occupied_cells},
                       {"candidates", t.candidates},
                       {"detections", detections},
                       {"total_ms", t.total_ms},
                       {"camera_view_ms", view_ms},
                       {"crop_ms", t.crop_ms},
                       {"features_ms", t.features_ms},
                       {"nms_ms", t.nms_ms},
                       {"peak_rss_mib", peakRssMiB()}};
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
                            {"refine_centre", detector.getCentreRefinement()},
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

int body(int argc, char** argv) {
  Vote3DeepDetector<pcl::PointXYZI> detector;
  const std::optional<Options> parsed = parseOptions(argc, argv, cropHelp(detector));
  if (!parsed) return app::kExitSuccess;
  const Options& opt = *parsed;

  const std::string models_dir = opt.models_dir.empty() ? bundledModelDirectory() : opt.models_dir;
  std::vector<Model> models;
  {
    app::InputScope scope(models_dir);
    models = app::loadModelDirectory(models_dir, opt.classes);
  }
  configureDetector(detector, models, opt);
  const CalibrationSource calibs(opt.calib);

  // Frames of this shard.
  const std::vector<Frame> frames = listFrames(opt.inputs);
  std::vector<Frame> mine;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(opt.shard_n)) == opt.shard_k)
      mine.push_back(frames[i]);
  std::error_code ec;
  fs::create_directories(opt.output, ec);
  if (!fs::is_directory(opt.output, ec))
    throw IoError(opt.output, "cannot create the output folder");

  std::cerr << "vote3deep_detect: " << mine.size() << " frames";
  if (opt.shard_n > 1)
    std::cerr << " (shard " << opt.shard_k << "/" << opt.shard_n << " of " << frames.size() << ")";
  std::cerr << ", classes";
  for (const Model& m : models) std::cerr << " " << m.metadata.class_name;
  std::cerr << ", " << detector.orientationBins().count() << " orientations\n";

  app::BatchFailures failures;
  BatchTally tally;
  tally.rss_start = peakRssMiB();
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZI>);
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const Frame& f = mine[i];
    const std::string out_path = (fs::path(opt.output) / (f.id + ".txt")).string();
    char line[160];
    std::snprintf(line, sizeof(line), "[%zu/%zu] %s", i + 1, mine.size(), f.id.c_str());
    app::progressLine(line);
    if (!opt.overwrite && fs::exists(out_path, ec)) {
      ++tally.skipped;
      continue;
    }
    try {
      app::InputScope scope(f.path);
      loadPointCloud(f.path, *cloud);
      const std::optional<KittiCalibration> calib = calibs.forFrame(f.id);
      std::vector<Detection> dets;
      double view_ms = 0;
      const std::vector<KittiObject> lines = detectFrame(detector, cloud, calib, dets, view_ms);
      std::string text;
      for (const KittiObject& o : lines) text += formatKittiLabelLine(o) + '\n';
      writeWholeFileAtomic(out_path, text);
      const DetectionTiming& t = detector.getLastTiming();
      tally.total_ms.add(t.total_ms + view_ms);
      for (const auto& [cls, ms] : t.class_ms) tally.class_ms[cls].add(ms);
      tally.frames.push_back(frameStats(f.id, cloud->size(), lines.size(), view_ms, t));
      tally.detections += lines.size();
      ++tally.done;
    } catch (const std::exception& e) {
      failures.fail(f.path, e);
    }
  }
  app::endProgressLine();
  tally.rss_end = peakRssMiB();

  printSummary(tally, failures.count());
  if (!opt.stats_file.empty())
    writeStats(opt.stats_file, tally, failures.count(), detector, opt.threads);
  return failures.finish(mine.size(), "frames");
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_detect", argc, argv, body); }
