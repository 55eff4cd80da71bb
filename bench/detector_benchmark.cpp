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
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "pcl_vote3deep/detection/centre_refinement.h"
#include "pcl_vote3deep/detection/heading_refinement.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/paper_models.h"
#include "pcl_vote3deep/io/camera_frustum_filter.h"
#include "pcl_vote3deep/io/frame_source.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

/// Current resident memory (MiB) from /proc/self/statm: unlike the peak, it shows growth.
double currentRssMiB() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  long pages_total = 0, pages_resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &pages_total, &pages_resident);
  std::fclose(f);
  return n == 2 ? pages_resident * 4096.0 / (1024.0 * 1024.0) : 0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::vector<int> intList(const std::string& s) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    out.push_back(std::stoi(s.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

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
    m.network = std::make_shared<Network>(paperModel(letter, m.metadata.box, 0.2f, 8));
    m.network->initializeHe(seed++);
    m.network->clampBiases();
    out.push_back(m);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  std::string models_dir = std::string(VOTE3DEEP_DATA_DIR) + "/models", json_path;
  std::vector<int> orientations{1, 2, 4, 8}, threads{1, 2};
  int repeats = 3, memory_frames = 0;
  bool engine_parallel = false;  // threads inside each layer instead of over the orientations
  bool camera_only = false;      // skip the 360-degree rows (quick A/B runs)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "detector_benchmark: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--models")
        models_dir = next();
      else if (a == "--orientations")
        orientations = intList(next());
      else if (a == "--threads")
        threads = intList(next());
      else if (a == "--repeats")
        repeats = std::max(1, std::stoi(next()));
      else if (a == "--json")
        json_path = next();
      else if (a == "--engine-parallel")
        engine_parallel = true;
      else if (a == "--camera-only")
        camera_only = true;
      else if (a == "--memory-frames")
        memory_frames = std::max(0, std::stoi(next()));
      else {
        std::cerr << "usage: detector_benchmark [--models DIR] [--orientations 1,2,4] "
                     "[--threads 1,2] [--repeats N] [--json FILE] [--memory-frames N] "
                     "[--engine-parallel] [--camera-only]\n";
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "detector_benchmark: bad value for " << a << "\n";
      return 2;
    }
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
  }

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
        det.setHeadingRefinement(defaultHeadingRefinementClasses());  // as vote3deep_detect
        det.setCentreRefinement(defaultCentreRefinementClasses());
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
    det.setHeadingRefinement(defaultHeadingRefinementClasses());
    det.setCentreRefinement(defaultCentreRefinementClasses());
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
    FILE* f = std::fopen(json_path.c_str(), "w");
    if (!f || std::fputs(out.dump(1).c_str(), f) < 0 || std::fclose(f) != 0) {
      std::cerr << "detector_benchmark: cannot write " << json_path << "\n";
      return 1;
    }
  }
  return 0;
}
