// training_benchmark DATA_DIR [FRAMES_FOR_HNM=100] [THREADS=0]: Car Model B, 8 filters, on a
// KITTI-layout folder (e.g. simulated frames from vote3deep_simulate).  Prints examples/s of the
// crop forward+backward pass (the paper's per-example training step, examples on the threads),
// the time of one hard-negative-mining pass (the detector over whole frames), and the
// extrapolated time of the target run: 100 epochs, mining every 10, on 1,000 frames.
#include <omp.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "pcl_vote3deep/training/trainer.h"

using namespace pcl_vote3deep;

namespace {
// CPU seconds of this process (all threads): on a shared machine the wall time depends on the
// other jobs; CPU time / cores estimates the wall time on an idle machine.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: training_benchmark DATA_DIR [HNM_FRAMES=100] [THREADS=0]\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    const int hnm_frames = argc > 2 ? std::atoi(argv[2]) : 100;
    TrainerOptions o;
    o.threads = argc > 3 ? std::atoi(argv[3]) : 0;
    o.hnm.score_threshold = 0.0f;
    const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
    TrainingSet train = TrainingSet::load({DataFolder{dir}}, "Car", {}, "training");
    const std::size_t frames = train.frames().size();
    std::vector<TrainingSet> val = {TrainingSet::load({DataFolder{dir}}, "Car", {}, "validation")};
    const std::string run =
        (std::filesystem::temp_directory_path() / "vote3deep_training_benchmark").string();
    Trainer t(o, std::move(train), std::move(val), run);
    const std::size_t n = t.numExamples();
    t.benchmarkForwardBackward(std::min<std::size_t>(n, 200));  // warm-up
    double c0 = cpuSeconds();
    const double eps = t.benchmarkForwardBackward(n);
    const double cpu_per_example = (cpuSeconds() - c0) / n;
    // Mining with the He-initialised model (the first round's worst case: many candidates) and
    // after one trained epoch (closer to later rounds).
    const double hnm0 = t.benchmarkMining(hnm_frames);
    t.train(nullptr, 1);
    c0 = cpuSeconds();
    const double hnm1 = t.benchmarkMining(hnm_frames);
    const double cpu_hnm1 = cpuSeconds() - c0;
    const int hf = std::min<int>(hnm_frames, static_cast<int>(frames));
    const double per_frame = hnm1 / hf;
    // Target: 1,000 frames, ~positives/frame as here, as many random negatives, +10 mined
    // negatives per frame and round (9 rounds over 100 epochs).
    const double pos_per_frame = static_cast<double>(t.numPositives()) / frames;
    double example_passes = 0.0;
    for (int e = 0; e < 100; ++e)
      example_passes += 1000.0 * (2.0 * pos_per_frame + 10.0 * (e / 10));
    const double train_s = example_passes / eps, mine_s = 9 * 1000.0 * per_frame;
    std::printf("training benchmark: Car Model B, 8 filters, %d threads, %zu frames of %s\n",
                threads, frames, dir.c_str());
    std::printf("| what | figure |\n|---|---|\n");
    std::printf("| examples (positives + random negatives) | %zu (%.1f positives/frame) |\n", n,
                pos_per_frame);
    std::printf("| forward+backward, examples/s | %.0f |\n", eps);
    std::printf("| one HNM pass over %d frames, untrained model | %.1f s |\n", hf, hnm0);
    std::printf("| one HNM pass over %d frames, after 1 epoch | %.1f s (%.2f s/frame) |\n", hf,
                hnm1, per_frame);
    std::printf("| target run (1,000 frames, 100 epochs, HNM every 10): example passes | %.3g |\n",
                example_passes);
    std::printf("| target run: training | %.1f min |\n", train_s / 60.0);
    std::printf("| target run: 9 HNM passes | %.1f min |\n", mine_s / 60.0);
    std::printf("| target run: total (no validation), wall at this load | %.1f min (target 60) |\n",
                (train_s + mine_s) / 60.0);
    std::printf("| CPU s per example (forward+backward) | %.2f ms |\n", 1e3 * cpu_per_example);
    std::printf("| CPU s per mined frame | %.3f s |\n", cpu_hnm1 / hf);
    const double idle_min =
        (example_passes * cpu_per_example + 9 * 1000.0 * cpu_hnm1 / hf) / threads / 60.0;
    std::printf(
        "| target run from CPU time / %d cores (idle machine, perfect scaling) | %.1f min |\n",
        threads, idle_min);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "training_benchmark: %s\n", e.what());
    return 1;
  }
}
