// vote3deep_simulate: writes a KITTI-format training/validation data set of simulated
// Velodyne HDL-64E frames with labels.
//
//   vote3deep_simulate -o DIR -n FRAMES [--seed S] [--config FILE] [-t THREADS]
//                      [--calib FILE] [--print-config] [--background DIR] [--overwrite]
//                      [--object-bank DIR [--bank-only]]
//
// --background DIR: hybrid frames -- simulated objects inserted into the real scans of DIR
// (KITTI layout or a folder of .bin/.pcd/.ply, labelled or not); frame i uses scan i mod n and
// its calibration (--calib / the default for scans without one).  A bad or empty background scan
// is named, its frames are skipped, the run goes on and exits with status 3.
//
// --object-bank DIR: every labelled Car, Pedestrian and Cyclist of the real frames of DIR (their
// points, boxes, classes) is kept in an object bank, and each frame gets some of them inserted
// (ObjectBankInserter: same range, new azimuth in the camera's view, mirrored at random, free
// space only, occlusion both ways), on top of its simulated or hybrid content; with --bank-only
// (needs --background) the real scans get the real objects alone.  A SemanticKITTI folder
// (velodyne/ and labels/) is taken too: its instances become objects with boxes fitted to their
// points (simulation/semantic_kitti_objects.h), from the scans of --bank-scans ID,ID,... .
//
// Output: DIR/velodyne/%06d.bin, DIR/label_2/%06d.txt, DIR/calib/%06d.txt,
// DIR/ImageSets/{train,val}.txt and DIR/vote3deep_dataset.json (the settings: seed, config,
// calibration, backgrounds).  An interrupted run continued with the same settings skips the
// frames already complete (and whole); a folder made with other settings, or holding frames not
// made by this tool, is refused unless --overwrite (which replaces its frames).
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app_common.h"
#include "pcl_vote3deep/simulation/dataset_runner.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/frame_simulator.h"
#include "pcl_vote3deep/simulation/hybrid_dataset.h"
#include "pcl_vote3deep/simulation/kitti_dataset_writer.h"
#include "pcl_vote3deep/simulation/object_bank.h"
#include "pcl_vote3deep/simulation/object_bank_inserter.h"
#include "pcl_vote3deep/simulation/semantic_kitti_objects.h"
#include "pcl_vote3deep/simulation/simulation_config.h"
#include "pcl_vote3deep/simulation/simulator_revision.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

/// Frame ids are KITTI's 6 digits.
constexpr int kMaxFrames = 1000000;

std::string formatDuration(double s) {
  char buf[32];
  const int t = static_cast<int>(s + 0.5);
  std::snprintf(buf, sizeof(buf), "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

nlohmann::json matrixJson(const double* data, int n) { return std::vector<double>(data, data + n); }

/// What the frames depend on, recorded in the output folder's manifest.
std::string settingsJson(std::uint64_t seed, const SimulationConfig& config,
                         const KittiCalibration& calib, const std::string& background,
                         std::size_t num_backgrounds, const std::string& bank_dir,
                         std::size_t bank_objects, bool bank_only,
                         const std::vector<std::string>& bank_scans) {
  nlohmann::json j;
  j["generator"] = bank_only ? "bank" : background.empty() ? "simulated" : "hybrid";
  j["simulator_revision"] = kSimulatorRevision;
  j["seed"] = seed;
  j["config"] = nlohmann::json::parse(simulationConfigToJson(config));
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> p2 = calib.P[2], tr = calib.Tr_velo_to_cam;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r0 = calib.R0_rect;
  j["calibration"] = {{"P2", matrixJson(p2.data(), 12)},
                      {"R0_rect", matrixJson(r0.data(), 9)},
                      {"Tr_velo_to_cam", matrixJson(tr.data(), 12)}};
  if (!background.empty()) {
    std::error_code ec;
    j["background"] = {
        {"folder", std::filesystem::absolute(background, ec).lexically_normal().string()},
        {"scans", num_backgrounds}};
  }
  if (!bank_dir.empty()) {
    std::error_code ec;
    j["object_bank"] = {
        {"folder", std::filesystem::absolute(bank_dir, ec).lexically_normal().string()},
        {"objects", bank_objects}};
    if (!bank_scans.empty()) j["object_bank"]["scans"] = bank_scans;
  }
  return j.dump();
}

int run(int argc, char** argv) {
  std::string out, config_path, calib_path, frames_text, seed_text = "0", threads_text = "1",
                                                         background, bank_dir, bank_scans_text;
  po::options_description desc(
      "vote3deep_simulate: simulated HDL-64E frames in KITTI's layout\nOptions");
  desc.add_options()("help,h", "show this help")("output,o", po::value(&out),
                                                 "output directory (created)")(
      "frames,n", po::value(&frames_text), "number of frames (1 .. 1000000)")(
      "seed,s", po::value(&seed_text)->default_value("0"),
      "scene seed, 0 .. 2^64-1 (frame i is reproducible from (seed, i))")(
      "config", po::value(&config_path), "JSON simulation config (see --print-config)")(
      "threads,t", po::value(&threads_text)->default_value("1"), "OpenMP threads across frames")(
      "calib", po::value(&calib_path), "KITTI calib file to use (default: KITTI frame 000000's)")(
      "print-config", "print the effective config as JSON and exit")(
      "background", po::value(&background),
      "folder of real scans (KITTI layout or .bin/.pcd/.ply, labelled or not): "
      "insert simulated objects into them (hybrid frames)")(
      "object-bank", po::value(&bank_dir),
      "folder of real labelled frames (KITTI layout): insert their Car, Pedestrian and Cyclist "
      "objects (points and boxes) into every frame, turned to new azimuths at the same range "
      "and mirrored at random")(
      "bank-scans", po::value(&bank_scans_text),
      "with a SemanticKITTI --object-bank folder (velodyne/ and labels/): the scans to take "
      "objects from, comma-separated ids (default: every labelled scan)")(
      "bank-only",
      "with --background and --object-bank: insert only the real objects, no "
      "simulated ones")("overwrite",
                        "replace the frames of an output folder made with other settings");
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, desc, po::positional_options_description(), vm,
                             {{"--out", "--output", "-o/--output"}, {"-c", "--config"}}))
    return app::kExitSuccess;
  const std::uint64_t seed = app::parseInteger<std::uint64_t>("--seed", seed_text);
  const int threads = app::parseInteger<int>("--threads", threads_text, 1, 1024);
  SimulationConfig config;
  if (!config_path.empty()) {
    const app::InputScope scope(config_path);
    config = loadSimulationConfig(config_path);
    config.validate();
  }
  config.validate();
  if (vm.count("print-config")) {
    std::cout << simulationConfigToJson(config) << "\n";
    return 0;
  }
  if (out.empty() || frames_text.empty())
    throw app::UsageError("-o/--output DIR and -n/--frames N are required (see --help)");
  const int frames = app::parseInteger<int>("--frames", frames_text, 1, kMaxFrames);
  KittiCalibration calib = defaultKittiCalibration();
  if (!calib_path.empty()) calib = KittiCalibration::load(calib_path);

  const bool bank_only = vm.count("bank-only") > 0;
  if (bank_only && (background.empty() || bank_dir.empty()))
    throw app::UsageError("--bank-only needs --background and --object-bank");
  ObjectBank bank;
  std::vector<std::string> bank_scans;
  if (!bank_dir.empty()) {
    const app::InputScope scope(bank_dir);
    if (std::filesystem::is_directory(std::filesystem::path(bank_dir) / "labels")) {
      std::stringstream list(bank_scans_text);
      for (std::string id; std::getline(list, id, ',');)
        if (!id.empty()) bank_scans.push_back(id);
      addSemanticKittiScans(bank, bank_dir, bank_scans, calib);
    } else if (!bank_scans_text.empty()) {
      throw app::UsageError("--bank-scans needs a SemanticKITTI --object-bank folder (labels/)");
    } else {
      bank.addFrames(FrameSource(bank_dir));
    }
    if (bank.empty())
      throw IoError(bank_dir,
                    "holds no labelled Car, Pedestrian or Cyclist with LiDAR points "
                    "(needs label_2/ and calib/)");
  }
  const ObjectBankInserter inserter(bank, BankInsertionParameters(), config.labeling);

  const FrameSimulator simulator(config, calib);
  std::unique_ptr<HybridDataset> hybrid;
  std::unique_ptr<FrameSource> real_scans;
  if (bank_only)
    real_scans = std::make_unique<FrameSource>(background);
  else if (!background.empty())
    hybrid = std::make_unique<HybridDataset>(background, config, calib);
  const KittiDatasetWriter writer(out, calib);
  DatasetRunOptions run;
  run.num_frames = frames;
  run.threads = threads;
  run.train_fraction = config.train_fraction;
  run.split_seed = seed;
  run.manifest = settingsJson(seed, config, calib, background,
                              hybrid       ? hybrid->numBackgrounds()
                              : real_scans ? real_scans->ids().size()
                                           : 0,
                              bank_dir, bank.size(), bank_only, bank_scans);
  run.overwrite = vm.count("overwrite") > 0;

  FrameProducer producer;
  if (real_scans) {
    producer = [&real_scans, &calib](int frame) {
      const auto& ids = real_scans->ids();
      const std::string& id = ids[static_cast<std::size_t>(frame) % ids.size()];
      SimulatedFrame f;
      real_scans->loadCloud(id, f.cloud);
      if (f.cloud.empty())
        throw IoError(real_scans->cloudPath(id),
                      "scan has no finite points (empty or all NaN), "
                      "frame " +
                          KittiDatasetWriter::frameId(frame));
      f.labels = real_scans->loadLabels(id).value_or(std::vector<KittiObject>{});
      f.calibration = real_scans->loadCalibration(id).value_or(calib);
      return f;
    };
  } else if (!hybrid) {
    producer = [&simulator, seed](int frame) { return simulator.simulate(seed, frame); };
  } else {
    producer = [&hybrid, seed](int frame) {
      KittiCalibration frame_calib;
      HybridFrame f = hybrid->produce(seed, frame, &frame_calib);
      if (f.frame.cloud.empty())
        throw IoError(hybrid->backgrounds().cloudPath(hybrid->backgroundId(frame)),
                      "background scan has no finite points (empty or all NaN), frame " +
                          KittiDatasetWriter::frameId(frame));
      // The frame's own calibration goes with it: the real labels refer to it.
      f.frame.calibration = frame_calib;
      return std::move(f.frame);
    };
  }

  if (!bank.empty())
    producer = [base = producer, &inserter, &calib, seed](int frame) {
      SimulatedFrame f = base(frame);
      BankInsertion b = inserter.generate(f.cloud, f.labels, f.calibration.value_or(calib),
                                          seed ^ 0x42414E4B00000000ull /* BANK */, frame);
      f.cloud = std::move(b.cloud);
      f.labels = std::move(b.labels);
      return f;
    };

  app::BatchFailures failures;
  std::size_t failures_reported = 0;
  int last_reported = -1;
  const ProgressCallback report = [&](const DatasetProgress& p) {
    for (; failures_reported < p.failures.size(); ++failures_reported)
      failures.fail("", p.failures[failures_reported].second);
    const int step = std::max(1, p.total / 100);
    if (p.finished == p.total || p.finished / step != last_reported) {
      last_reported = p.finished / step;
      char line[160];
      std::snprintf(line, sizeof(line), "frame %d/%d  %.2f frames/s  %.0f points/frame  ETA %s   ",
                    p.finished, p.total, p.frames_per_s,
                    p.written > 0 ? static_cast<double>(p.points) / p.written : 0.0,
                    formatDuration(p.eta_s).c_str());
      app::progressLine(line);
    }
  };
  app::progressLine("checking " + out + " for finished frames ...");
  const DatasetProgress done = DatasetRunner(writer, run).run(producer, report);
  app::endProgressLine();
  std::printf(
      "wrote %d frames (%d already complete, skipped; %d damaged, redone; %zu failed) to %s in "
      "%.1f s: %.2f frames/s with %d thread(s), %.0f points/frame\n",
      done.written, done.skipped, done.redone, done.failures.size(), out.c_str(), done.elapsed_s,
      done.elapsed_s > 0 ? done.written / done.elapsed_s : 0.0, threads,
      done.written > 0 ? static_cast<double>(done.points) / done.written : 0.0);
  std::fflush(stdout);
  return failures.finish(static_cast<std::size_t>(frames), "frames");
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_simulate", argc, argv, run); }
