// detector_benchmark: whole-detector timing on the real frames in data/ -- per frame total and
// per-class time, occupied cells per layer, orientations, threads, peak resident memory -- as a
// table (and JSON).  Camera view (CameraFrustumFilter indices, the KITTI setting, computed once
// per frame outside the timing) and full 360-degree frames, 1 and 2 threads, several
// orientation counts, medians over repeated runs.  A memory mode runs many frames (the sample
// frames repeated) and reports peak resident memory at start and end.
//
//   detector_benchmark [--models DIR] [--orientations 1,2,4,8] [--threads 1,2] [--repeats 3]
//                      [--json FILE] [--memory-frames 1000] [--scans DIR ...] [--max-scans N]
//                      [--table3 FILE] [--score-bound] [--ab-score-bound]
//                      [--ab-score-search CLASS=S,M[,SY]] [--ab-shared-first-layer]
//
// --scans adds the 360-degree scans of a folder (FrameSource: KITTI layout or plain; frames
// without a calibration have no camera view and time in the 360 rows only), e.g. the fifty raw
// scans of ../shared/data/kitti_raw_unlabelled.  Every row breaks a frame down into crop,
// features, each class's network, NMS + refinement (medians over frames), and per layer the
// occupied input cells, voted cells, cells computed (the score layer skips the columns its exact
// bound rules out: SparseVotingConvolution::setScoreBound), output cells and the non-zero
// fraction after ReLU; --table3 writes those per-layer figures as the markdown tables of the
// paper's Table III (docs/results.md).  --score-bound turns the exact score bound on;
// --ab-score-bound times it against the plain layer in the same process (the detections are
// checked identical); --ab-shared-first-layer likewise times the classes' first layers run
// separately against shared (Vote3DeepDetector::setShareFirstLayer, on by default).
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
#include <functional>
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
  std::string set;  ///< the folder's name
};

/// Per layer and frame: the medians (over runs) of one model's layer figures per orientation.
struct LayerSeries {
  std::vector<double> cells_in, voted, scored, out, nonzero, ms;
};

/// value with `digits` decimals (markdown cells).
std::string fixed(double value, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, value);
  return b;
}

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
      "camera-only", "skip the 360-degree rows (quick A/B runs)")(
      "scans", po::value<std::vector<std::string>>()->composing(),
      "also time the 360-degree scans of this folder (repeatable)")(
      "max-scans", po::value<std::string>()->default_value("0"),
      "at most this many frames of each --scans folder (0: all)")(
      "table3", po::value<std::string>(),
      "write the per-layer figures (the paper's Table III) as markdown to FILE")(
      "score-bound", "skip the score-layer columns an exact bound rules out (off by default)")(
      "ab-score-search", po::value<std::vector<std::string>>()->composing(),
      "CLASS=STRIDE,MARGIN[,STRIDE_Y] (repeatable): then time each frame with that coarse-to-fine "
      "score "
      "search off and on, alternating in this process, and print the ratios and how many "
      "frames' detections it changed")(
      "ab-shared-first-layer",
      "then time each frame with the classes' first layers run separately and shared "
      "(Vote3DeepDetector::setShareFirstLayer), alternating in this process (the detections are "
      "checked identical), and print the ratios (first layer and whole frame)")(
      "ab-score-bound",
      "then time each frame with the score bound off and on, alternating in this process, and "
      "print the ratios (score layer and whole frame; last thread and orientation count)");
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
  const std::vector<std::string> scan_dirs =
      vm.count("scans") ? vm["scans"].as<std::vector<std::string>>() : std::vector<std::string>();
  const int max_scans =
      app::parseInteger<int>("--max-scans", vm["max-scans"].as<std::string>(), 0, 100000000);
  const std::string table3_path = vm.count("table3") ? vm["table3"].as<std::string>() : "";
  if (vm.count("score-bound")) SparseVotingConvolution::setScoreBound(true);
  std::map<std::string, ScoreSearch> ab_search;
  if (vm.count("ab-score-search"))
    for (const std::string& t : vm["ab-score-search"].as<std::vector<std::string>>()) {
      const auto eq = t.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("--ab-score-search '" + t +
                                    "' is not CLASS=STRIDE,MARGIN[,STRIDE_Y]");
      ab_search[t.substr(0, eq)] = parseScoreSearch(t.substr(eq + 1));
    }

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
  std::vector<std::pair<std::string, int>> folders;  // folder, frame limit (0: all)
  for (const char* set : {"kitti_sample", "kitti_extra"})
    folders.emplace_back(std::string(VOTE3DEEP_DATA_DIR) + "/" + set, 0);
  for (const std::string& d : scan_dirs) {
    if (!fs::is_directory(d, ec)) throw std::runtime_error("--scans " + d + ": not a folder");
    folders.emplace_back(d, max_scans);
  }
  for (const auto& [dir, limit] : folders) {
    if (!fs::is_directory(dir, ec)) continue;
    FrameSource src(dir);
    int taken = 0;
    for (const std::string& id : src.ids()) {
      if (limit > 0 && taken >= limit) break;
      ++taken;
      Frame f;
      f.name = id;
      f.set = fs::path(dir).filename().string();
      f.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
      src.loadCloud(id, *f.cloud);
      if (const auto calib = src.loadCalibration(id)) {
        CameraFrustumFilter<pcl::PointXYZI> view;
        view.setCalibration(*calib);
        view.setInputCloud(f.cloud);
        f.camera_view = std::make_shared<pcl::Indices>();
        view.filter(*f.camera_view);
      }
      f.all = std::make_shared<pcl::Indices>(f.cloud->size());
      std::iota(f.all->begin(), f.all->end(), 0);
      f.full_scan = id != "002155" && id != "007347";  // cropped to the camera's view
      frames.push_back(f);
    }
  }
  std::size_t n_camera = 0, n_full = 0;
  for (const Frame& f : frames) n_camera += f.camera_view != nullptr, n_full += f.full_scan;
  std::printf(
      "detector_benchmark: %zu real frames (%zu with a camera view, %zu full 360-degree scans), "
      "%s; score bound %s; median of %d runs per frame, then the median over frames\n",
      frames.size(), n_camera, n_full, model_note.c_str(),
      SparseVotingConvolution::scoreBound() ? "on" : "off", repeats);
  std::printf("%-7s %4s %3s | %9s |", "view", "N", "thr", "total ms");
  for (const Model& m : models) std::printf(" %10s ms", m.metadata.class_name.c_str());
  std::printf(" | %8s %7s %9s | %8s\n", "feat ms", "NMS ms", "cells", "RSS MiB");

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
        std::vector<double> total, feat, cells, nms;
        std::map<std::string, std::vector<double>> cls_ms;
        std::map<std::string, std::vector<LayerSeries>> layers;
        for (const Frame& f : frames) {
          if (camera ? !f.camera_view : !f.full_scan) continue;
          det.setInputCloud(f.cloud);
          det.setIndices(camera ? f.camera_view : f.all);
          std::vector<double> runs, runs_feat, runs_nms;
          std::map<std::string, std::vector<double>> runs_cls;
          std::map<std::string, std::vector<std::vector<double>>> runs_layer_ms;
          std::vector<Detection> d;
          det.detect(d);  // warm-up (page faults, thread pool)
          for (int r = 0; r < repeats; ++r) {
            det.detect(d);
            const DetectionTiming& tm = det.getLastTiming();
            runs.push_back(tm.total_ms);
            runs_feat.push_back(tm.features_ms);
            runs_nms.push_back(tm.nms_ms);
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
          nms.push_back(median(runs_nms));
          const int n_bins = det.orientationBins().count();
          cells.push_back(static_cast<double>(tm.occupied_cells) / n_bins);
          for (auto& [c, v] : runs_cls) cls_ms[c].push_back(median(v));
          for (std::size_t mi = 0; mi < models.size(); ++mi) {
            const std::string& c = models[mi].metadata.class_name;
            const auto it = tm.layer_stats.find(c);
            if (it == tm.layer_stats.end()) continue;
            int runs_on = 0;  // the bins this model ran on (its own count, or all)
            for (int k = 0; k < n_bins; ++k) runs_on += det.runsOnBin(mi, k);
            std::vector<LayerSeries>& ls = layers[c];
            ls.resize(it->second.size());
            for (std::size_t l = 0; l < it->second.size(); ++l) {
              const double per = 1.0 / std::max(1, runs_on);
              const LayerStats& st = it->second[l];
              ls[l].cells_in.push_back(static_cast<double>(st.cells_in) * per);
              ls[l].out.push_back(static_cast<double>(st.cells_out) * per);
              ls[l].voted.push_back(static_cast<double>(st.cells_voted) * per);
              ls[l].scored.push_back(static_cast<double>(st.cells_scored) * per);
              ls[l].nonzero.push_back(st.fraction_nonzero);  // already averaged over the bins
              ls[l].ms.push_back(median(runs_layer_ms[c][l]) * per);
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
                              {"nms_refinement_ms_median", median(nms)},
                              {"input_cells_per_orientation_median", median(cells)},
                              {"peak_rss_mib", rss}};
        for (const Model& m : models) {
          const std::string& c = m.metadata.class_name;
          std::printf(" %13.1f", median(cls_ms[c]));
          row["class_ms_median"][c] = median(cls_ms[c]);
          const auto medians = [&](std::vector<double> LayerSeries::*field) {
            std::vector<double> m;
            for (const LayerSeries& l : layers[c]) m.push_back(median(l.*field));
            return m;
          };
          row["layer_cells_in_median"][c] = medians(&LayerSeries::cells_in);
          row["layer_cells_out_median"][c] = medians(&LayerSeries::out);
          row["layer_cells_voted_median"][c] = medians(&LayerSeries::voted);
          row["layer_cells_scored_median"][c] = medians(&LayerSeries::scored);
          row["layer_nonzero_median"][c] = medians(&LayerSeries::nonzero);
          row["layer_ms_median"][c] = medians(&LayerSeries::ms);
        }
        std::printf(" | %8.1f %7.1f %9.0f | %8.0f\n", median(feat), median(nms), median(cells),
                    rss);
        out.push_back(row);
      }
    }
  }
  std::printf(
      "class ms: network time summed over the orientations (thread time); cells: "
      "occupied input cells per orientation\n");
  std::printf(
      "per layer and orientation it ran on (camera view, N = %s, %d thread(s)): voted cells "
      "(computed) -> output cells (the score layer's: above threshold), thread ms\n",
      orientations.back() == 0 ? "own" : std::to_string(orientations.back()).c_str(),
      threads.back());
  for (const Model& m : models) {
    const std::string& c = m.metadata.class_name;
    std::printf("  %-10s", c.c_str());
    for (const auto& row : out)
      if (row["view"] == "camera" && row["orientations_requested"] == orientations.back() &&
          row["threads"] == threads.back())
        for (std::size_t l = 0; l < row["layer_ms_median"][c].size(); ++l)
          std::printf("  L%zu %.0f (%.0f) -> %.0f, %.1f ms", l + 1,
                      row["layer_cells_voted_median"][c][l].get<double>(),
                      row["layer_cells_scored_median"][c][l].get<double>(),
                      row["layer_cells_out_median"][c][l].get<double>(),
                      row["layer_ms_median"][c][l].get<double>());
    std::printf("\n");
  }

  // Same-process A/B runs: `set(det, on)` switches the setting, alternating per frame; exact
  // settings must leave every detection unchanged, others count the frames they change.
  // `first`: report each class's first layer instead of its score layer.
  const auto ab = [&](const char* what, bool exact,
                      const std::function<void(Vote3DeepDetector<pcl::PointXYZI>&, bool)>& set,
                      bool first = false) {
    std::printf(
        "%s A/B (same process, alternating, min of %d runs per frame and setting; "
        "%d thread(s)): median over frames of on / off\n",
        what, repeats, threads.back());
    for (const bool camera : {true, false}) {
      if (!camera && camera_only) continue;
      Vote3DeepDetector<pcl::PointXYZI> det;
      det.setModels(models);
      det.setNumOrientations(orientations.back());
      det.setNumThreads(threads.back());
      std::vector<double> total_ratio, total_on;
      std::map<std::string, std::vector<double>> layer_ratio, layer_on;
      int changed = 0;
      for (const Frame& f : frames) {
        if (camera ? !f.camera_view : !f.full_scan) continue;
        det.setInputCloud(f.cloud);
        det.setIndices(camera ? f.camera_view : f.all);
        std::vector<Detection> d[2];
        double best_total[2] = {1e300, 1e300};
        std::map<std::string, double> best_layer[2];
        for (int r = 0; r <= repeats; ++r)
          for (const int on : {0, 1}) {
            set(det, on == 1);
            det.detect(d[on]);
            if (r == 0) continue;  // warm-up
            const DetectionTiming& tm = det.getLastTiming();
            best_total[on] = std::min(best_total[on], tm.total_ms);
            for (const auto& [c, st] : tm.layer_stats) {
              const double ms = st.empty() ? 0.0 : 1e3 * (first ? st.front() : st.back()).seconds;
              auto it = best_layer[on].find(c);
              if (it == best_layer[on].end() || ms < it->second) best_layer[on][c] = ms;
            }
          }
        set(det, false);
        bool same = d[0].size() == d[1].size();
        for (std::size_t i = 0; same && i < d[0].size(); ++i)
          same = d[0][i].score == d[1][i].score && d[0][i].class_name == d[1][i].class_name;
        if (!same && exact)
          throw std::runtime_error(std::string(what) + " changed the detections of frame " +
                                   f.name);
        changed += same ? 0 : 1;
        total_ratio.push_back(best_total[1] / best_total[0]);
        total_on.push_back(best_total[1]);
        for (const auto& [c, ms] : best_layer[1]) {
          layer_ratio[c].push_back(ms / std::max(1e-9, best_layer[0][c]));
          layer_on[c].push_back(ms);
        }
      }
      if (total_ratio.empty()) continue;
      std::printf("  %-7s %zu frames, detections changed in %d; whole frame %.3f (%.1f ms on);",
                  camera ? "camera" : "360", total_ratio.size(), changed, median(total_ratio),
                  median(total_on));
      for (const auto& [c, v] : layer_ratio)
        std::printf("  %s %s layer %.3f (%.1f ms on)", c.c_str(), first ? "first" : "score",
                    median(v), median(layer_on[c]));
      std::printf("\n");
    }
  };
  if (vm.count("ab-score-bound"))
    ab("score bound", true, [&](Vote3DeepDetector<pcl::PointXYZI>&, bool on) {
      SparseVotingConvolution::setScoreBound(on || vm.count("score-bound") > 0);
    });
  if (vm.count("ab-shared-first-layer"))
    ab(
        "shared first layer", true,
        [&](Vote3DeepDetector<pcl::PointXYZI>& det, bool on) { det.setShareFirstLayer(on); }, true);
  if (!ab_search.empty())
    ab("score search", false, [&](Vote3DeepDetector<pcl::PointXYZI>& det, bool on) {
      for (const auto& [c, s] : ab_search) det.setScoreSearch(c, on ? s : ScoreSearch());
    });

  if (!table3_path.empty()) {
    std::ofstream md(table3_path);
    md << "Per class, layer and orientation (median over frames), " << threads.back()
       << " thread(s), orientations "
       << (orientations.back() == 0 ? std::string("the models' own")
                                    : std::to_string(orientations.back()))
       << "; score bound " << (SparseVotingConvolution::scoreBound() ? "on" : "off")
       << ". Cells in: occupied input cells; voted: output cells whose receptive field holds "
          "one; computed: the voted cells of the columns the score layer's exact bound "
          "leaves; out: output cells after ReLU (the score layer's: above the threshold); "
          "non-zero: (cell, map) entries of the output that are non-zero.\n";
    for (const auto& row : out) {
      if (row["orientations_requested"] != orientations.back() || row["threads"] != threads.back())
        continue;
      md << "\n**" << (row["view"] == "camera" ? "Camera view" : "360-degree scans") << "** ("
         << row["frames"].get<std::size_t>() << " frames, " << row["orientations"].get<int>()
         << " bins; total " << fixed(row["total_ms_median"].get<double>(), 1) << " ms, features "
         << fixed(row["features_ms_median"].get<double>(), 1) << " ms, NMS + refinement "
         << fixed(row["nms_refinement_ms_median"].get<double>(), 1) << " ms)\n\n";
      md << "| class | layer | kernel | ms | cells in | voted | computed | out | non-zero |\n"
            "|---|---:|---|---:|---:|---:|---:|---:|---:|\n";
      for (const Model& m : models) {
        const std::string& c = m.metadata.class_name;
        for (std::size_t l = 0; l < m.network->numLayers(); ++l) {
          const SparseVotingConvolution& L = m.network->layer(l);
          const auto v = [&](const char* key) { return row[key][c][l].get<double>(); };
          md << "| " << c << " | " << l + 1 << " | " << L.kernel().x << "×" << L.kernel().y << "×"
             << L.kernel().z << ", " << L.inChannels() << "→" << L.outChannels()
             << (L.relu() ? " ReLU" : "") << " | " << fixed(v("layer_ms_median"), 2) << " | "
             << fixed(v("layer_cells_in_median"), 0) << " | "
             << fixed(v("layer_cells_voted_median"), 0) << " | "
             << fixed(v("layer_cells_scored_median"), 0) << " | "
             << fixed(v("layer_cells_out_median"), 0) << " | "
             << (L.relu() ? fixed(100.0 * v("layer_nonzero_median"), 1) + " %" : std::string("–"))
             << " |\n";
        }
      }
    }
    md.close();
    if (!md) throw std::runtime_error(table3_path + ": cannot write");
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
