// vote3deep_realism: how far simulated LiDAR frames are from real ones, as the detector sees
// them -- occupied 0.2 m cells, points per cell, ground returns, far and dark returns,
// reflectance spread, returns per car at 5-20 m, the distributions of the cell features above
// the ground and the AUC of a classifier told to separate the two sets' cells
// (SimToRealStatistics).
//
//   vote3deep_realism SIM_DIR REAL_DIR[,REAL_DIR2...] [--json FILE] [--seed S] [--frames N]
//                     [--objects-by-range CLASS [--range-edges 0,20,40,60]]
//
// Both sides are KITTI-layout (or plain cloud) folders; either may be simulated or real (real
// against real gives the noise floor).  A comma joins several folders into one side.
#include <boost/program_options.hpp>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/realism/realism_statistics.h"
#include "pcl_vote3deep/realism/sim_to_real_statistics.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

// Every labelled object of one class, at any range, occlusion and truncation, with its returns:
// what --objects-by-range tables.
RealismStatistics everyObjectCounter(const std::string& object_class) {
  RealismParameters p;
  p.object_type = object_class;
  p.object_min_range = 0.0f;
  p.object_max_range = std::numeric_limits<float>::infinity();
  p.object_max_occlusion = 3;
  p.object_max_truncation = 1.0f;
  p.object_min_points = 0;
  return RealismStatistics(p);
}

SimToRealSummary measure(const SimToRealStatistics& stats, const std::string& dirs,
                         std::size_t max_frames, int& frames_read,
                         const RealismStatistics* object_counter,
                         std::vector<ObjectPointCount>& objects) {
  std::vector<SimToRealFrame> frames;
  for (const std::string& dir : app::parseNameList("folders", dirs)) {
    const FrameSource src(dir);
    std::size_t n = 0;
    for (const std::string& id : src.ids()) {
      if (max_frames && n++ >= max_frames) break;
      app::InputScope scope(src.cloudPath(id));
      app::progressLine(dir + ": frame " + id);
      pcl::PointCloud<pcl::PointXYZI> cloud;
      src.loadCloud(id, cloud);
      const auto labels = src.loadLabels(id).value_or(std::vector<KittiObject>{});
      const auto calib = src.loadCalibration(id);
      if (!labels.empty() && !calib)
        throw std::runtime_error("frame " + id + " has labels but no calib file (" +
                                 src.calibPath(id) + ")");
      frames.push_back(stats.compute(cloud, labels, calib.value_or(KittiCalibration())));
      if (object_counter && calib) {
        const auto counts = object_counter->objectCounts(cloud, labels, *calib);
        objects.insert(objects.end(), counts.begin(), counts.end());
      }
    }
  }
  app::endProgressLine();
  frames_read = static_cast<int>(frames.size());
  return stats.summarize(frames);
}

nlohmann::json summaryJson(const SimToRealSummary& s, const std::string& dirs) {
  return {{"folders", dirs},
          {"frames", s.frames},
          {"full_frames", s.full_frames},
          {"points_per_frame", s.points_per_frame},
          {"cells_per_frame", s.cells_per_frame},
          {"points_per_cell", s.points_per_cell},
          {"ground_fraction", s.ground_fraction},
          {"far_fraction", s.far_fraction},
          {"dark_fraction", s.dark_fraction},
          {"reflectance_std", s.reflectance_std},
          {"cars", s.cars},
          {"car_points_median", s.car_points_median},
          {"far_cars", s.far_cars},
          {"far_car_cabin_share", s.far_car_cabin_share},
          {"cells_above_ground", s.cells.size()},
          {"mean_reflectance_histogram", s.mean_reflectance_histogram},
          {"c_planar_histogram", s.planar_histogram},
          {"c_linear_histogram", s.linear_histogram}};
}

int run(int argc, char** argv) {
  std::string sim_dirs, real_dirs, json_path, seed_text = "1", frames_text = "0", object_class,
                                              edges_text = "0,20,40,60";
  po::options_description desc(
      "vote3deep_realism: simulated vs real LiDAR frames, as the detector sees them\n"
      "usage: vote3deep_realism SIM_DIR REAL_DIR[,REAL_DIR2...] [options]\noptions");
  desc.add_options()("help,h", "this help")("sim", po::value(&sim_dirs), "first side (positional)")(
      "real", po::value(&real_dirs), "second side, the reference (positional)")(
      "json", po::value(&json_path), "also write every figure as JSON to this file")(
      "seed", po::value(&seed_text)->default_value("1"), "classifier cell draw and split")(
      "frames", po::value(&frames_text)->default_value("0"),
      "at most this many frames per folder (0: all)")(
      "objects-by-range", po::value(&object_class),
      "also table each side's labelled objects of this class (e.g. Car) by range: count, "
      "returns inside the box (median and quartiles), occluded share; every range, occlusion "
      "and truncation")("range-edges", po::value(&edges_text)->default_value("0,20,40,60"),
                        "the bins of --objects-by-range, ascending metres (the last bin is open)");
  po::positional_options_description pos;
  pos.add("sim", 1).add("real", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, desc, pos, vm)) return app::kExitSuccess;
  if (sim_dirs.empty() || real_dirs.empty())
    throw app::UsageError("two folders needed: SIM_DIR REAL_DIR");
  const auto seed = app::parseInteger<std::uint64_t>("--seed", seed_text);
  const auto max_frames = app::parseInteger<std::size_t>("--frames", frames_text);

  std::vector<float> edges;
  for (const double e : app::parseRealList("--range-edges", edges_text))
    edges.push_back(static_cast<float>(e));
  if (edges.empty()) throw app::UsageError("--range-edges: no edge");
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (!(edges[i] > edges[i - 1])) throw app::UsageError("--range-edges: edges must ascend");

  const SimToRealStatistics stats;
  const std::optional<RealismStatistics> counter =
      object_class.empty() ? std::nullopt
                           : std::optional<RealismStatistics>(everyObjectCounter(object_class));
  int n_sim = 0, n_real = 0;
  std::vector<ObjectPointCount> sim_objects, real_objects;
  const SimToRealSummary sim =
      measure(stats, sim_dirs, max_frames, n_sim, counter ? &*counter : nullptr, sim_objects);
  const SimToRealSummary real =
      measure(stats, real_dirs, max_frames, n_real, counter ? &*counter : nullptr, real_objects);
  for (const auto* side : {&sim, &real})
    if (side->full_frames == 0)
      throw std::runtime_error((side == &sim ? sim_dirs : real_dirs) +
                               ": no full 360-degree scan among its frames");
  const SimToRealComparison cmp = stats.compare(sim, real, seed);
  std::cout << "first side:  " << sim_dirs << " (" << n_sim << " frames, " << sim.full_frames
            << " full scans, " << sim.cells.size() << " cells above the ground)\n"
            << "second side: " << real_dirs << " (" << n_real << " frames, " << real.full_frames
            << " full scans, " << real.cells.size() << " cells above the ground)\n"
            << "classifier: " << cmp.classifier_train_cells << " training / "
            << cmp.classifier_test_cells << " test cells, seed " << seed << "\n\n"
            << simToRealMarkdownTable(cmp, sim, real, "first", "second");
  int met = 0;
  for (const auto& r : cmp.rows) met += r.within();
  std::cout << "\n" << met << " of " << cmp.rows.size() << " targets met\n";
  if (counter)
    for (const auto& [name, objects] :
         {std::pair{sim_dirs, &sim_objects}, std::pair{real_dirs, &real_objects}})
      std::cout << "\n"
                << object_class << " labels of " << name << " by range:\n"
                << objectsByRangeMarkdownTable(objectsByRange(*objects, edges));
  if (!json_path.empty()) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : cmp.rows)
      rows.push_back({{"quantity", r.quantity},
                      {"kind", r.kind},
                      {"first", r.simulated},
                      {"second", r.real},
                      {"value", r.value},
                      {"target", r.target},
                      {"within", r.within()}});
    const nlohmann::json j = {{"first", summaryJson(sim, sim_dirs)},
                              {"second", summaryJson(real, real_dirs)},
                              {"seed", seed},
                              {"classifier_train_cells", cmp.classifier_train_cells},
                              {"classifier_test_cells", cmp.classifier_test_cells},
                              {"rows", rows}};
    app::InputScope scope(json_path);
    std::ofstream out(json_path);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write the JSON file");
    std::cout << "wrote " << json_path << "\n";
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_realism", argc, argv, run); }
