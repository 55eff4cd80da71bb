// vote3deep_simulate: writes a KITTI-format training/validation data set of simulated
// Velodyne HDL-64E frames with labels.
//
//   vote3deep_simulate --out DIR --frames N [--seed S] [--config FILE] [--threads T]
//                      [--calib FILE] [--print-config] [--background DIR]
//
// --background DIR: hybrid frames -- simulated objects inserted into the real scans of DIR
// (KITTI layout or a folder of .bin/.pcd/.ply, labelled or not); frame i uses scan i mod n and
// its calibration (--calib / the default for scans without one).
//
// Output: DIR/velodyne/%06d.bin, DIR/label_2/%06d.txt, DIR/calib/%06d.txt,
// DIR/ImageSets/{train,val}.txt.  An interrupted run continued with the same arguments skips
// the frames already complete.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>
#include <string>

#include "pcl_vote3deep/simulation/dataset_runner.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/hybrid_dataset.h"
#include "pcl_vote3deep/simulation/kitti_dataset_writer.h"
#include "pcl_vote3deep/simulation/simulation_config.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

struct Options {
  std::string out, config, calib;
  int frames = 0;
  unsigned long long seed = 0;
  int threads = 1;
};

std::string formatDuration(double s) {
  char buf[32];
  const int t = static_cast<int>(s + 0.5);
  std::snprintf(buf, sizeof(buf), "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  po::options_description desc(
      "vote3deep_simulate: simulated HDL-64E frames in KITTI's layout\nOptions");
  desc.add_options()("help,h", "show this help")("out,o", po::value(&opt.out),
                                                 "output directory (created)")(
      "frames,n", po::value(&opt.frames), "number of frames")(
      "seed,s", po::value(&opt.seed)->default_value(0),
      "scene seed (frame i is reproducible from (seed, i))")(
      "config,c", po::value(&opt.config), "JSON simulation config (see --print-config)")(
      "threads,t", po::value(&opt.threads)->default_value(1), "OpenMP threads across frames")(
      "calib", po::value(&opt.calib), "KITTI calib file to use (default: KITTI frame 000000's)")(
      "print-config", "print the effective config as JSON and exit");
  // Hybrid frames (--background DIR) register their options here.
  std::string background;
  desc.add_options()("background", po::value(&background),
                     "folder of real scans (KITTI layout or .bin/.pcd/.ply, labelled or not): "
                     "insert simulated objects into them (hybrid frames)");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    const SimulationConfig config =
        opt.config.empty() ? SimulationConfig() : loadSimulationConfig(opt.config);
    config.validate();
    if (vm.count("print-config")) {
      std::cout << simulationConfigToJson(config) << "\n";
      return 0;
    }
    if (opt.out.empty() || opt.frames <= 0)
      throw std::invalid_argument("--out DIR and --frames N (> 0) are required (see --help)");
    if (opt.threads < 1) throw std::invalid_argument("--threads must be >= 1");
    const KittiCalibration calib =
        opt.calib.empty() ? defaultKittiCalibration() : KittiCalibration::load(opt.calib);

    // The frame producer: fully simulated frames (hybrid frames plug in here).
    const FrameSimulator simulator(config, calib);
    const std::uint64_t seed = opt.seed;
    FrameProducer producer = [&simulator, seed](int frame) {
      return simulator.simulate(seed, frame);
    };

    const KittiDatasetWriter writer(opt.out, calib);
    DatasetRunOptions run;
    run.num_frames = opt.frames;
    run.threads = opt.threads;
    run.train_fraction = config.train_fraction;
    run.split_seed = seed;
    const DatasetRunner runner(writer, run);
    int last_reported = -1;
    const ProgressCallback report = [&](const DatasetProgress& p) {
      const int step = std::max(1, p.total / 100);
      if (p.finished == p.total || p.finished / step != last_reported) {
        last_reported = p.finished / step;
        std::fprintf(stderr, "\rframe %d/%d  %.2f frames/s  %.0f points/frame  ETA %s   ",
                     p.finished, p.total, p.frames_per_s,
                     p.written > 0 ? static_cast<double>(p.points) / p.written : 0.0,
                     formatDuration(p.eta_s).c_str());
      }
    };
    const DatasetProgress done =
        background.empty()
            ? runner.run(producer, report)
            : HybridDataset(background, config, calib).write(opt.out, run, seed, report);
    std::fprintf(stderr, "\n");
    std::printf(
        "wrote %d frames (%d already complete, skipped) to %s in %.1f s: %.2f frames/s "
        "with %d thread(s), %.0f points/frame\n",
        done.written, done.skipped, opt.out.c_str(), done.elapsed_s,
        done.elapsed_s > 0 ? done.written / done.elapsed_s : 0.0, opt.threads,
        done.written > 0 ? static_cast<double>(done.points) / done.written : 0.0);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "vote3deep_simulate: error: " << e.what() << "\n";
    return 1;
  }
}
