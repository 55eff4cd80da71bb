// simulation_benchmark: speed of the LiDAR scene simulator on one core -- whole frames (scene
// generation, Embree build, 64-laser scan, KITTI labelling) and each stage alone.  Frames cycle
// through 16 different scenes.  Counters: frames/s, rays/s, points per frame, triangles.
#include <benchmark/benchmark.h>

#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"

using namespace pcl_vote3deep;

namespace {

SimulationConfig configWithSteps(int steps) {
  SimulationConfig c;
  c.sensor.azimuth_steps = steps;
  return c;
}

// Whole frame; arg = firings per laser and turn (2083: the device at 10 Hz, the default;
// 4000: the 0.09 deg of KITTI's setup page, 256k rays).
void BM_SimulateFrame(benchmark::State& state) {
  const FrameSimulator sim(configWithSteps(static_cast<int>(state.range(0))),
                           defaultKittiCalibration());
  int frame = 0;
  double points = 0, rays = 0, tris = 0;
  for (auto _ : state) {
    const SimulatedFrame f = sim.simulate(1, frame++ % 16);
    points += f.cloud.size();
    rays += f.rays_cast;
    tris += f.scene_triangles;
    benchmark::DoNotOptimize(f.cloud.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["frames_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  state.counters["points_per_frame"] = points / n;
  state.counters["triangles"] = tris / n;
}
BENCHMARK(BM_SimulateFrame)->Arg(2083)->Arg(4000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_GenerateScene(benchmark::State& state) {
  const SceneGenerator gen;
  int frame = 0;
  for (auto _ : state) {
    Scene s = gen.generate(1, frame++ % 16);
    benchmark::DoNotOptimize(s.objects.data());
  }
}
BENCHMARK(BM_GenerateScene)->Unit(benchmark::kMillisecond);

void BM_BuildEmbreeScene(benchmark::State& state) {
  const SceneGenerator gen;
  std::vector<Scene> scenes;
  for (int i = 0; i < 16; ++i) scenes.push_back(gen.generate(1, i));
  int frame = 0;
  for (auto _ : state) {
    RayCaster rc;
    rc.build(scenes[frame++ % 16]);
    benchmark::DoNotOptimize(rc.numTriangles());
  }
}
BENCHMARK(BM_BuildEmbreeScene)->Unit(benchmark::kMillisecond);

// Scan only (ray casting + return model), scene and Embree structure prebuilt.
void BM_Scan(benchmark::State& state) {
  const SceneGenerator gen;
  const Scene scene = gen.generate(1, 0);
  RayCaster rc;
  rc.build(scene);
  const LidarSimulator lidar(
      Hdl64eSensor(configWithSteps(static_cast<int>(state.range(0))).sensor));
  SimulatedScan scan;
  std::uint64_t seed = 0;
  double rays = 0;
  for (auto _ : state) {
    lidar.scan(rc, scene, seed++, scan);
    rays += scan.rays_cast;
    benchmark::DoNotOptimize(scan.cloud.data());
  }
  state.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(scan.cloud.size());
}
BENCHMARK(BM_Scan)->Arg(2083)->Arg(4000)->Unit(benchmark::kMillisecond);

void BM_Label(benchmark::State& state) {
  const FrameSimulator sim(SimulationConfig(), defaultKittiCalibration());
  Scene scene;
  SimulatedScan scan;
  sim.simulate(1, 0, scene, scan);
  RayCaster rc;
  rc.build(scene);
  for (auto _ : state) {
    auto labels = sim.labeler().label(scene, rc, scan, 1);
    benchmark::DoNotOptimize(labels.data());
  }
}
BENCHMARK(BM_Label)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
