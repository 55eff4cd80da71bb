// detector_benchmark: whole-detector timing on the real frames in data/ -- per frame total and
// per-class time, occupied cells per layer, orientations, threads, peak resident memory -- as a
// table (and JSON).  Camera view (CameraFrustumFilter indices, the KITTI setting, computed once
// per frame outside the timing) and full 360-degree frames, 1 and 2 threads, several
// orientation counts, medians over repeated runs.  A memory mode runs many frames (the sample
// frames repeated) and reports peak resident memory at start and end.
//
//   detector_benchmark [--models DIR] [--orientations 1,2,4,8] [--threads 1,2] [--repeats 3]
//                      [--json FILE] [--memory-frames 1000]
//
// Orientation count 0 is the models' own: N = the largest of their counts, each model on the
// bins of its own count (Vote3DeepDetector::runsOnBin); its rows say "own".
//
// Without --models, the bundled data/models are used if present, else He-initialised networks
// of the paper's test-submission architectures (Car Model B, Pedestrian and Cyclist Model D,
// 8 filters) -- their timing is labelled "untrained" (trained models are sparser or denser
// depending on the L1 penalty: docs/results.md, sparsity study).
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/paper_models.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/default_refinement.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "process_memory.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace pcl_vote3deep;
using app::currentRssMiB;
using app::peakRssMiB;

namespace {

struct Frame {
  std::string name;
  pcl::PointCloud<pcl::PointXYZI>::Ptr cloud;
  pcl::IndicesPtr camera_view;  ///< the points the left colour camera sees (CameraFrustumFilter)
  pcl::IndicesPtr all;          ///< every point
  bool full_scan = true;
};

std::vector<Model> untrainedPaperModels() {
  std::vector<Model> out;
  const std::pair<const char*, char> spec[] = {{"Car", 'B'}, {"Pedestrian", 'D'}, {"Cyclist", 'D'}};
  std::uint32_t seed = 1;
  for (const auto& [cls, letter] : spec) {
    Model m;
    m.metadata.class_name = cls;
    m.metadata.box = defaultClassBox(cls);
    m.metadata.orientation_bins = 4;
    m.metadata.score_threshold = 0.0f;
    m.network = std::make_shared<Network>(paperModel(letter, m.metadata.box, kDefaultCellSize, 8));
    m.network->initializeHe(seed++);
    m.network->clampBiases();
    out.push_back(m);
  }
  return out;
}

int run(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  std::string models_dir = std::string(VOTE3DEEP_DATA_DIR) + "/models", json_path;
  std::string orientations_text, threads_text, repeats_text, memory_frames_text;
  po::options_description opts("detector_benchmark options");
  opts.add_options()("help,h", "this help")(
      "models", po::value(&models_dir)->default_value(models_dir), "folder of .v3dmodel files")(
      "orientations", po::value(&orientations_text)->default_value("1,2,4,8"),
      "orientation counts to time (0: the models' own)")(
      "threads", po::value(&threads_text)->default_value("1,2"), "thread counts to time")(
      "repeats", po::value(&repeats_text)->default_value("3"), "timed runs per frame")(
      "json", po::value(&json_path), "also write the rows as JSON to FILE")(
      "memory-frames", po::value(&memory_frames_text)->default_value("0"),
      "then run this many frames and report resident memory (0: skip)")(
      "engine-parallel", "threads inside each layer instead of over the orientations")(
      "camera-only", "skip the 360-degree rows (quick A/B runs)");
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, opts, {}, vm)) return app::kExitSuccess;
  const std::vector<int> orientations =
      app::parseIntList("--orientations", orientations_text, 0, 360);
  const std::vector<int> threads = app::parseIntList("--threads", threads_text, 1, 1024);
  const int repeats = app::parseInteger<int>("--repeats", repeats_text, 1, 1000000);
  const int memory_frames =
      app::parseInteger<int>("--memory-frames", memory_frames_text, 0, 100000000);
  const bool engine_parallel = vm.count("engine-parallel") > 0;
  const bool camera_only = vm.count("camera-only") > 0;

  std::vector<Model> models;
  std::string model_note = "bundled models (" + models_dir + ")";
  std::error_code ec;
  if (fs::is_directory(models_dir, ec)) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(models_dir))
      if (e.path().extension() == ".v3dmodel") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) models.push_back(loadModel(f));
  }
  if (models.empty()) {
    models = untrainedPaperModels();
    model_note = "untrained He-initialised Car B / Pedestrian D / Cyclist D, 8 filters";
  }  // The refinements as vote3deep_detect gives them: the models', or their class's default.
  for (Model& m : models) m.metadata.refinement = refinementOrDefault(m.metadata);

  std::vector<Frame> frames;
  for (const char* set : {"kitti_sample", "kitti_extra"}) {
    const std::string dir = std::string(VOTE3DEEP_DATA_DIR) + "/" + set;
    if (!fs::is_directory(dir, ec)) continue;
    FrameSource src(dir);
    for (const std::string& id : src.ids()) {
      Frame f;
      f.name = id;
      f.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
      src.loadCloud(id, *f.cloud);
      CameraFrustumFilter<pcl::PointXYZI> view;
      view.setCalibration(src.loadCalibration(id).value());
      view.setInputCloud(f.cloud);
      f.camera_view = std::make_shared<pcl::Indices>();
      view.filter(*f.camera_view);
      f.all = std::make_shared<pcl::Indices>(f.cloud->size());
      std::iota(f.all->begin(), f.all->end(), 0);
      f.full_scan = id != "002155" && id != "007347";  // cropped to the camera's view
      frames.push_back(f);
    }
  }
  std::printf(
      "detector_benchmark: %zu real frames, %s; median of %d runs per frame, then the "
      "median over frames\n",
      frames.size(), model_note.c_str(), repeats);
  std::printf("%-7s %4s %3s | %9s |", "view", "N", "thr", "total ms");
  for (const Model& m : models) std::printf(" %10s ms", m.metadata.class_name.c_str());
  std::printf(" | %8s %9s | %8s\n", "feat ms", "cells", "RSS MiB");

  nlohmann::json out = nlohmann::json::array();
  for (const bool camera : {true, false}) {
    if (!camera && camera_only) continue;
    for (const int n : orientations) {
      for (const int t : threads) {
        Vote3DeepDetector<pcl::PointXYZI> det;
        det.setModels(models);
        det.setNumOrientations(n);
        det.setNumThreads(t);
        if (engine_parallel)
          det.setParallelism(Vote3DeepDetector<pcl::PointXYZI>::Parallelism::kEngine);
        std::vector<double> total, feat, cells;
        std::map<std::string, std::vector<double>> cls_ms;
        std::map<std::string, std::vector<std::vector<double>>> layer_cells, layer_voted, layer_ms;
        for (const Frame& f : frames) {
          if (!camera && !f.full_scan) continue;
          det.setInputCloud(f.cloud);
          det.setIndices(camera ? f.camera_view : f.all);
          std::vector<double> runs, runs_feat;
          std::map<std::string, std::vector<double>> runs_cls;
          std::map<std::string, std::vector<std::vector<double>>> runs_layer_ms;
          std::vector<Detection> d;
          det.detect(d);  // warm-up (page faults, thread pool)
          for (int r = 0; r < repeats; ++r) {
            det.detect(d);
            const DetectionTiming& tm = det.getLastTiming();
            runs.push_back(tm.total_ms);
            runs_feat.push_back(tm.features_ms);
            for (const auto& [c, ms] : tm.class_ms) runs_cls[c].push_back(ms);
            for (const auto& [c, st] : tm.layer_stats) {
              auto& v = runs_layer_ms[c];
              v.resize(st.size());
              for (std::size_t l = 0; l < st.size(); ++l) v[l].push_back(1e3 * st[l].seconds);
            }
          }
          const DetectionTiming& tm = det.getLastTiming();
          total.push_back(median(runs));
          feat.push_back(median(runs_feat));
          const int n_bins = det.orientationBins().count();
          cells.push_back(static_cast<double>(tm.occupied_cells) / n_bins);
          for (auto& [c, v] : runs_cls) cls_ms[c].push_back(median(v));
          for (std::size_t mi = 0; mi < models.size(); ++mi) {
            const std::string& c = models[mi].metadata.class_name;
            const auto it = tm.layer_stats.find(c);
            if (it == tm.layer_stats.end()) continue;
            int runs_on = 0;  // the bins this model ran on (its own count, or all)
            for (int k = 0; k < n_bins; ++k) runs_on += det.runsOnBin(mi, k);
            auto &lc = layer_cells[c], &lv = layer_voted[c], &lm = layer_ms[c];
            lc.resize(it->second.size());
            lv.resize(it->second.size());
            lm.resize(it->second.size());
            for (std::size_t l = 0; l < it->second.size(); ++l) {
              const double per = 1.0 / std::max(1, runs_on);
              lc[l].push_back(static_cast<double>(it->second[l].cells_out) * per);
              lv[l].push_back(static_cast<double>(it->second[l].cells_voted) * per);
              lm[l].push_back(median(runs_layer_ms[c][l]) * per);
            }
          }
        }
        const double rss = peakRssMiB();
        std::printf("%-7s %4s %3d | %9.1f |", camera ? "camera" : "360",
                    n == 0 ? "own" : std::to_string(n).c_str(), t, median(total));
        nlohmann::json row = {{"view", camera ? "camera" : "360"},
                              {"orientations", det.orientationBins().count()},
                              {"orientations_requested", n},  // 0: the models' own
                              {"threads", t},
                              {"frames", total.size()},
                              {"total_ms_median", median(total)},
                              {"features_ms_median", median(feat)},
                              {"input_cells_per_orientation_median", median(cells)},
                              {"peak_rss_mib", rss}};
        for (const Model& m : models) {
          const std::string& c = m.metadata.class_name;
          std::printf(" %13.1f", median(cls_ms[c]));
          row["class_ms_median"][c] = median(cls_ms[c]);
          const auto medians = [](const std::vector<std::vector<double>>& layers) {
            std::vector<double> m;
            for (const auto& v : layers) m.push_back(median(v));
            return m;
          };
          row["layer_cells_out_median"][c] = medians(layer_cells[c]);
          row["layer_cells_voted_median"][c] = medians(layer_voted[c]);
          row["layer_ms_median"][c] = medians(layer_ms[c]);
        }
        std::printf(" | %8.1f %9.0f | %8.0f\n", median(feat), median(cells), rss);
        out.push_back(row);
      }
    }
  }
  std::printf(
      "class ms: network time summed over the orientations (thread time); cells: "
      "occupied input cells per orientation\n");
  std::printf(
      "per layer and orientation it ran on (camera view, N = %s, %d thread(s)): voted cells -> "
      "output cells (the score layer keeps none), thread ms\n",
      orientations.back() == 0 ? "own" : std::to_string(orientations.back()).c_str(),
      threads.back());
  for (const Model& m : models) {
    const std::string& c = m.metadata.class_name;
    std::printf("  %-10s", c.c_str());
    for (const auto& row : out)
      if (row["view"] == "camera" && row["orientations_requested"] == orientations.back() &&
          row["threads"] == threads.back())
        for (std::size_t l = 0; l < row["layer_ms_median"][c].size(); ++l)
          std::printf("  L%zu %.0f -> %.0f, %.1f ms", l + 1,
                      row["layer_cells_voted_median"][c][l].get<double>(),
                      row["layer_cells_out_median"][c][l].get<double>(),
                      row["layer_ms_median"][c][l].get<double>());
    std::printf("\n");
  }

  if (memory_frames > 0) {
    Vote3DeepDetector<pcl::PointXYZI> det;
    det.setModels(models);
    det.setNumThreads(threads.back());
    std::vector<Detection> d;
    const double start = currentRssMiB();
    double after_first = 0;
    for (int i = 0; i < memory_frames; ++i) {
      const Frame& f = frames[static_cast<std::size_t>(i) % frames.size()];
      det.setInputCloud(f.cloud);
      det.setIndices(f.camera_view);
      det.detect(d);
      if (i == static_cast<int>(frames.size()) - 1) after_first = currentRssMiB();
    }
    const double end = currentRssMiB();
    std::printf(
        "memory: %d frames (camera view): resident %.0f MiB before, %.0f MiB after the "
        "first pass over the %zu frames, %.0f MiB at the end (peak %.0f MiB)\n",
        memory_frames, start, after_first, frames.size(), end, peakRssMiB());
    out.push_back({{"memory_frames", memory_frames},
                   {"rss_mib_start", start},
                   {"rss_mib_after_first_pass", after_first},
                   {"rss_mib_end", end},
                   {"peak_rss_mib", peakRssMiB()}});
  }
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    f << out.dump(1);
    f.close();
    if (!f) throw std::runtime_error(json_path + ": cannot write");
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("detector_benchmark", argc, argv, run); }
