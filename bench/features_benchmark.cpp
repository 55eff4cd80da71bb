// features_benchmark: times VoxelFeatureEstimation (filter() -> centroids, computeFeatureGrid ->
// all 6 features) next to pcl::VoxelGrid<PointXYZI> with the same leaf size on every frame of
// data/kitti_sample/velodyne, in the same process.  Counters: points, occupied cells.  After the
// run a table of median CPU times and the ratios VoxelFeatureEstimation / VoxelGrid is printed
// (VFE_grid_yaw: computeFeatureGrid with yaw 0.3 rad, the detector's rotated case).
//
//   features_benchmark [--cell 0.2] --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZI>;
float g_cell = pcl_vote3deep::kDefaultCellSize;

void benchVoxelGrid(benchmark::State& state, Cloud::ConstPtr cloud) {
  pcl::VoxelGrid<pcl::PointXYZI> vg;
  vg.setLeafSize(g_cell, g_cell, g_cell);
  vg.setInputCloud(cloud);
  Cloud out;
  for (auto _ : state) {
    vg.filter(out);
    benchmark::DoNotOptimize(out.points.data());
  }
  state.counters["points"] = static_cast<double>(cloud->size());
  state.counters["cells"] = static_cast<double>(out.size());
}

void benchFilter(benchmark::State& state, Cloud::ConstPtr cloud) {
  pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(g_cell);
  vfe.setInputCloud(cloud);
  Cloud out;
  for (auto _ : state) {
    vfe.filter(out);
    benchmark::DoNotOptimize(out.points.data());
  }
  state.counters["points"] = static_cast<double>(cloud->size());
  state.counters["cells"] = static_cast<double>(out.size());
}

void benchGrid(benchmark::State& state, Cloud::ConstPtr cloud, float yaw, bool indexed) {
  pcl_vote3deep::VoxelFeatureEstimation<pcl::PointXYZI> vfe;
  vfe.setCellSize(g_cell);
  vfe.setYaw(yaw);
  vfe.setInputCloud(cloud);
  pcl_vote3deep::SparseFeatureGrid grid;
  for (auto _ : state) {
    vfe.computeFeatureGrid(grid);
    // The grid builds its coordinate hash index lazily; "indexed" includes building it.
    if (indexed) benchmark::DoNotOptimize(grid.index().size());
    benchmark::DoNotOptimize(grid.features().data());
  }
  state.counters["points"] = static_cast<double>(cloud->size());
  state.counters["cells"] = static_cast<double>(grid.size());
}

/// Console reporter that also remembers the median CPU time of every benchmark.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> median_ms;
  std::map<std::string, double> cells;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (!median && !single) continue;
      const std::string name = r.run_name.function_name;
      // CPU time: on a shared machine it excludes the time the thread was preempted.
      median_ms[name] = r.GetAdjustedCPUTime() *
                        benchmark::GetTimeUnitMultiplier(benchmark::kMillisecond) /
                        benchmark::GetTimeUnitMultiplier(r.time_unit);
      auto it = r.counters.find("cells");
      if (it != r.counters.end()) cells[name] = it->second.value;
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  // Own option first: --cell S.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cell") == 0 && i + 1 < argc) {
      g_cell = std::strtof(argv[++i], nullptr);
      continue;
    }
    args.push_back(argv[i]);
  }
  int bargc = static_cast<int>(args.size());
  benchmark::Initialize(&bargc, args.data());

  const std::filesystem::path dir =
      std::filesystem::path(VOTE3DEEP_DATA_DIR) / "kitti_sample" / "velodyne";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".bin") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> ids;
  for (const auto& f : files) {
    Cloud::Ptr cloud(new Cloud);
    pcl_vote3deep::loadPointCloud(f.string(), *cloud);
    const std::string id = f.stem().string();
    ids.push_back(id);
    benchmark::RegisterBenchmark(("VoxelGrid/" + id).c_str(), benchVoxelGrid, cloud)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("VFE_filter/" + id).c_str(), benchFilter, cloud)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("VFE_grid/" + id).c_str(), benchGrid, cloud, 0.0f, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("VFE_grid_yaw/" + id).c_str(), benchGrid, cloud, 0.3f, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("VFE_grid_indexed/" + id).c_str(), benchGrid, cloud, 0.0f, true)
        ->Unit(benchmark::kMillisecond);
  }
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\ncell %.3f m; median CPU ms; ratio = VoxelFeatureEstimation / pcl::VoxelGrid\n",
              g_cell);
  std::printf("%-8s %7s %9s %10s %9s %9s %9s %8s %7s %6s %7s\n", "frame", "cells", "VoxelGrid",
              "VFE_filter", "VFE_grid", "grid_yaw", "grid_idx", "r_filter", "r_grid", "r_yaw",
              "r_idx");
  for (const std::string& id : ids) {
    auto get = [&](const std::string& k) {
      auto it = reporter.median_ms.find(k + "/" + id);
      return it == reporter.median_ms.end() ? -1.0 : it->second;
    };
    const double vg = get("VoxelGrid"), vf = get("VFE_filter"), vgr = get("VFE_grid"),
                 vy = get("VFE_grid_yaw"), vi = get("VFE_grid_indexed");
    if (vg <= 0.0) continue;
    std::printf("%-8s %7.0f %9.3f %10.3f %9.3f %9.3f %9.3f %8.3f %7.3f %6.3f %7.3f\n", id.c_str(),
                reporter.cells["VFE_grid/" + id], vg, vf, vgr, vy, vi, vf / vg, vgr / vg, vy / vg,
                vi / vg);
  }
  return 0;
}
