// vote3deep_train: trains a class model (Vote3Deep Models A-E) on KITTI-layout data by the
// paper's procedure (training/trainer.h), on one machine or, under mpirun, on several processes.
//
//   vote3deep_train DIR[:WEIGHT] [DIR[:WEIGHT]...] -o RUN_DIR (--val IDS | --val-data DIR) ...
//   vote3deep_train --resume RUN_DIR [--epochs N]
//   vote3deep_train DIR... --init MODEL --unlabelled DIR [--unlabelled DIR...] --rounds N
//                   --val-data DIR -o RUN_DIR ...      (self-training, training/self_trainer.h)
//
// (--data DIRS and --out RUN_DIR are the old spellings: accepted for one release, with a
// deprecation warning.)
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app_common.h"
#include "model_directory.h"
#include "pcl_vote3deep/evaluation/label_frames.h"
#include "pcl_vote3deep/training/mpi_communicator.h"
#include "pcl_vote3deep/training/self_trainer.h"
#include "pcl_vote3deep/training/trainer.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

std::string sparsityText(const std::vector<double>& s) {
  std::ostringstream o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof(b), "%s%.0f%%", i ? "/" : "", 100.0 * s[i]);
    o << b;
  }
  return o.str();
}

/// "42 s", "3 min 05 s", "1 h 02 min": a duration for an ETA.
std::string durationText(double seconds) {
  char b[48];
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60)
    std::snprintf(b, sizeof(b), "%ld s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof(b), "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(b, sizeof(b), "%ld h %02ld min", s / 3600, (s / 60) % 60);
  return b;
}

/// Estimated times left: of the current phase (training batches, mined frames) from its rate so
/// far, and of the run from the mean epoch time of this session.
class ProgressClock {
 public:
  /// "ETA 12 s" for `done` of `total` steps of the phase `phase` of `epoch` ("" before a step).
  std::string phaseEta(const char* phase, int epoch, std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (phase != phase_ || epoch != epoch_ || done < done_) {
      phase_ = phase;
      epoch_ = epoch;
      start_ = now;
      start_done_ = done;
    }
    done_ = done;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (done <= start_done_ || total <= done || elapsed <= 0.0) return "";
    return "  ETA " + durationText(elapsed * static_cast<double>(total - done) /
                                   static_cast<double>(done - start_done_));
  }
  /// "  run ETA 3 min 05 s" after an epoch of `seconds`, `left` epochs to go.
  std::string runEta(double seconds, int left) {
    epoch_seconds_ += seconds;
    ++epochs_timed_;
    if (left <= 0) return "";
    return "  run ETA " + durationText(epoch_seconds_ / epochs_timed_ * left);
  }

 private:
  std::string phase_;
  int epoch_ = -1;
  std::size_t done_ = 0, start_done_ = 0;
  std::chrono::steady_clock::time_point start_;
  double epoch_seconds_ = 0.0;
  int epochs_timed_ = 0;
};

/// prefix: "round 2/3 " in self-training, else "".
void printProgress(const TrainingProgress& p, bool is_root, const std::string& prefix = "") {
  if (!is_root) return;
  static ProgressClock clock;
  char buf[512];
  if (std::string(p.phase) == "train") {
    const int width = 24;
    const int fill = p.batches ? static_cast<int>(width * p.batch / p.batches) : 0;
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(width, '.');
    std::snprintf(buf, sizeof(buf),
                  "epoch %d/%d [%s] loss %.4f (hinge %.4f, L1 %.4f)  %.0f examples/s%s", p.epoch,
                  p.epochs, bar.c_str(), p.loss, p.hinge, p.l1, p.examples_per_s,
                  clock.phaseEta(p.phase, p.epoch, p.batch, p.batches).c_str());
    app::progressLine(prefix + buf);
  } else if (std::string(p.phase) == "mining") {
    std::snprintf(buf, sizeof(buf), "epoch %d/%d hard negative mining, frame %zu/%zu%s", p.epoch,
                  p.epochs, p.batch, p.batches,
                  clock.phaseEta(p.phase, p.epoch, p.batch, p.batches).c_str());
    app::progressLine(prefix + buf);
  } else if (std::string(p.phase) == "validation") {
    std::snprintf(buf, sizeof(buf), "epoch %d/%d validation ...", p.epoch, p.epochs);
    app::progressLine(prefix + buf);
  } else if (p.record) {
    const EpochRecord& r = *p.record;
    app::endProgressLine();
    std::ostringstream o;
    char line[256];
    std::snprintf(line, sizeof(line),
                  "epoch %3d/%d  loss %.4f  hinge %.4f  L1 %.4f  acc %.3f  %zu ex (%zu+ %zu-, %zu "
                  "mined)  %.0f ex/s  %.1f s  sparsity %s",
                  r.epoch, p.epochs, r.loss, r.hinge, r.l1, r.accuracy, r.examples, r.positives,
                  r.negatives, r.mined, r.examples_per_s, r.seconds,
                  sparsityText(r.sparsity).c_str());
    o << line;
    for (std::size_t v = 0; v < r.validation.size(); ++v) {
      const ValidationResult& x = r.validation[v];
      std::snprintf(line, sizeof(line),
                    "  val%zu AP 2D %.1f BEV %.1f 3D %.1f (loose 2D %.1f 3D %.1f)", v + 1,
                    x.ap_image, x.ap_bev, x.ap_3d, x.ap_image_loose, x.ap_3d_loose);
      o << line;
    }
    if (r.mined_added) o << "  +" << r.mined_added << " hard negatives";
    o << clock.runEta(r.seconds, p.epochs - r.epoch);
    std::cout << prefix << o.str() << std::endl;
  }
}

/// One round's figures: "sim_val 2D 61.2 [40.1, 80.3] BEV ...".
std::string figuresText(const SelfTrainingRound& r) {
  std::ostringstream o;
  for (const SelfTrainingFigures& f : r.validation) {
    char b[256];
    std::snprintf(b, sizeof(b), "  %s 2D %.1f [%.1f, %.1f] BEV %.1f [%.1f, %.1f] 3D %.1f",
                  f.set.c_str(), f.ap_2d, f.ap_2d_low, f.ap_2d_high, f.ap_bev, f.ap_bev_low,
                  f.ap_bev_high, f.ap_3d);
    o << b;
  }
  return o.str();
}

void printSelfTrainingProgress(const SelfTrainingProgress& p) {
  static ProgressClock clock;
  char prefix[64];
  std::snprintf(prefix, sizeof(prefix), "round %d/%d ", p.round, p.rounds);
  const std::string phase = p.phase;
  if (phase == "training") {
    printProgress(*p.training, true, prefix);
  } else if (phase == "pseudo-labels") {
    char b[256];
    std::snprintf(b, sizeof(b), "%spseudo-labels, scan %zu/%zu%s", prefix, p.done, p.total,
                  clock.phaseEta("pseudo", p.round, p.done, p.total).c_str());
    app::progressLine(b);
  } else if (phase == "evaluation") {
    app::progressLine(std::string(prefix) + "measuring on the validation frames ...");
  } else if (phase == "round" && p.record) {
    const SelfTrainingRound& r = *p.record;
    app::endProgressLine();
    std::ostringstream o;
    if (r.round == 0) {
      o << "round 0 " << (p.resumed ? "(finished before) " : "") << "(the start model " << r.model
        << "):" << figuresText(r);
    } else {
      o << prefix << (p.resumed ? "(finished before) " : "") << r.counts.positives
        << " pseudo-labels, " << r.counts.ignored << " ignored, in " << r.counts.scans << " scans ("
        << r.counts.views << " views):" << figuresText(r) << "  -> "
        << (r.kept ? "kept" : "not kept");
    }
    std::cout << o.str() << std::endl;
  }
}

/// Self-training (--unlabelled, or --resume of a self-training run folder).
int runSelfTraining(std::unique_ptr<SelfTrainer> trainer) {
  trainer->run(printSelfTrainingProgress);
  app::endProgressLine();
  const std::string dir = trainer->runDir();
  std::cout << "done: " << trainer->stopReason() << "; best model -> " << trainer->bestModel()
            << ", report " << dir << "/report.md, " << dir << "/report.json\n";
  return app::kExitSuccess;
}

int run(int argc, char** argv) {
  std::vector<std::string> data_dirs;
  std::string data, cls = "Car", model = "B", train_ids, val_ids, val_data, out, resume, init;
  std::string filters = "8", epochs = "100", threads = "0", seed = "1", hnm_every = "10",
              hnm_per_frame = "10", val_every = "5", orientations = "4", min_points = "5", l1 = "0",
              hnm_threshold = "-0.5", val_threshold = "-0.5", stop_after = "0",
              hnm_max_overlap = "0.25", output_percentile = "50", positive_fraction = "0",
              learning_rate = "0.001";
  std::vector<std::string> unlabelled;
  std::string rounds = "3", pseudo_threshold = "1", ignore_threshold, unlabelled_weight = "1";
  bool overwrite = false, label_box = false;
  po::options_description desc(
      "vote3deep_train: train a Vote3Deep class model on KITTI-layout data (velodyne/, label_2/,\n"
      "calib/) by the paper's procedure; the defaults are the paper's settings.  Under\n"
      "`mpirun -np K` the batches and hard negative mining are split across the processes.\n"
      "usage: vote3deep_train DIR[:WEIGHT] [DIR[:WEIGHT]...] -o RUN_DIR --val-data DIR "
      "[options]\n"
      "       vote3deep_train --resume RUN_DIR [--epochs N]\n"
      "       vote3deep_train DIR... --init MODEL --unlabelled DIR [--unlabelled DIR...] "
      "--rounds N --val-data DIR -o RUN_DIR [options]   (self-training)\n"
      "Options");
  desc.add_options()("help,h", "show this help")(
      "input", po::value(&data_dirs),
      "DIR[:WEIGHT] (positional, one or more; commas join several in one argument): training "
      "folders of real, simulated or hybrid frames; WEIGHT = how often each folder's examples "
      "are drawn per epoch, default 1")("class", po::value(&cls)->default_value("Car"),
                                        "class: Car, Pedestrian or Cyclist")(
      "model", po::value(&model)->default_value("B"), "Table I model A, B, C, D or E")(
      "filters", po::value(&filters)->default_value("8"), "feature maps of the hidden layers")(
      "l1", po::value(&l1)->default_value("0"),
      "L1 activation penalty weight (Table III: 0, 1e-3, 1e-2, 1e-1)")(
      "epochs", po::value(&epochs)->default_value("100"), "training epochs")(
      "train", po::value(&train_ids),
      "file of training frame ids (applied to every --data folder)")(
      "val", po::value(&val_ids),
      "file of validation frame ids, taken from the --data folders (exclusive with --val-data)")(
      "val-data", po::value(&val_data),
      "validation folders DIR[,DIR...]: each is its own validation set (the first picks 'best')")(
      "output,o", po::value(&out), "run folder: checkpoint, best/last models, log.csv, PNG curves")(
      "overwrite", po::bool_switch(&overwrite),
      "start a new run in an -o/--output folder that holds one (its files are replaced)")(
      "resume", po::value(&resume),
      "continue the run in this folder exactly where it stopped (with --epochs: extend a "
      "finished or shorter run to that many epochs)")(
      "init", po::value(&init),
      "fine-tune: start from this model file's (or run folder's best model's) weights and "
      "boxes instead of He initialisation (--model and --filters default to its architecture)")(
      "label-box", po::bool_switch(&label_box),
      "with --init: detections report the training labels' --output-percentile box instead of "
      "the init model's (labels drawn by another convention; the fixed box stays the model's)")(
      "unlabelled", po::value(&unlabelled)->composing(),
      "self-training (with --init): folders of scans nobody labelled (repeat, or commas): each "
      "round the model's confident detections there become labels, uncertain ones are ignored, "
      "and the model is fine-tuned on the training folders plus those scans; a KITTI-layout "
      "folder's labelled frames are used only outside their camera's view")(
      "rounds", po::value(&rounds)->default_value("3"),
      "self-training: at most this many rounds; they stop at the first that does not raise the "
      "first --val-data set's moderate 2D AP")(
      "pseudo-threshold", po::value(&pseudo_threshold)->default_value("1"),
      "self-training: detections scoring at least this become labels")(
      "ignore-threshold", po::value(&ignore_threshold),
      "self-training: detections from this score up to --pseudo-threshold are ignored (DontCare: "
      "no negatives there); below it is background (default: the --init model's threshold)")(
      "unlabelled-weight", po::value(&unlabelled_weight)->default_value("1"),
      "self-training: sampling weight of the pseudo-labelled frames")(
      "learning-rate", po::value(&learning_rate)->default_value("0.001"),
      "SGD learning rate (the paper's 1e-3; lower for fine-tuning)")(
      "threads,t", po::value(&threads)->default_value("0"), "threads (0: all cores)")(
      "seed", po::value(&seed)->default_value("1"), "random seed")(
      "hnm-every", po::value(&hnm_every)->default_value("10"),
      "epochs between hard negative mining rounds (0: none)")(
      "hnm-per-frame", po::value(&hnm_per_frame)->default_value("10"),
      "false positives mined per training frame")("hnm-threshold",
                                                  po::value(&hnm_threshold)->default_value("-0.5"),
                                                  "detector score threshold while mining")(
      "positive-fraction", po::value(&positive_fraction)->default_value("0"),
      "draw (augmented) positives often enough to make at least this fraction of each epoch's "
      "examples once mining has added negatives (0: each example once, the paper's)")(
      "output-percentile", po::value(&output_percentile)->default_value("50"),
      "percentile of the training labels' sizes that detections report (the fixed box is the "
      "95th; 0: report the fixed box)")(
      "hnm-max-overlap", po::value(&hnm_max_overlap)->default_value("0.25"),
      "a mined detection is false below this bird's-eye IoU with every object of the class "
      "(0.5: poorly localised detections of real objects become negatives too)")(
      "val-every", po::value(&val_every)->default_value("5"), "epochs between validations")(
      "val-threshold", po::value(&val_threshold)->default_value("-0.5"),
      "detector score threshold for validation")(
      "orientations", po::value(&orientations)->default_value("4"),
      "orientation bins over 180 degrees (4 = the paper's 8 over 360)")(
      "min-points", po::value(&min_points)->default_value("5"),
      "points a label's box needs to become a positive")(
      "stop-after", po::value(&stop_after)->default_value("0"),
      "stop after this many epochs of this call (0: run to the end; for tests of --resume)");
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, desc, pos, vm,
                             {{"--data", "", "the training folders as arguments"},
                              {"--out", "--output", "-o/--output"}}))
    return app::kExitSuccess;
  data = app::joinNames(data_dirs);

  const int stop = app::parseInteger<int>("--stop-after", stop_after, 0);
  Communicator::Ptr comm;
  if (mpiAvailable() && launchedByMpi())
    comm = std::make_shared<MpiCommunicator>(&argc, &argv);
  else
    comm = std::make_shared<SingleProcessCommunicator>();
  const bool root = comm->rank() == 0;
  const auto progress = [root](const TrainingProgress& p) { printProgress(p, root); };

  std::unique_ptr<Trainer> trainer;
  if (!resume.empty() && SelfTrainer::isRunFolder(resume)) {
    for (const auto& [name, value] : vm)
      if (!value.defaulted() && name != "resume")
        throw app::UsageError("--resume of a self-training run takes the run folder only: " +
                              std::string(name == "input" ? "the training folders" : "--" + name) +
                              " and the other options come from its selftrain.json");
    if (comm->size() > 1) throw app::UsageError("self-training runs in one process (no mpirun)");
    auto st = SelfTrainer::resume(resume);
    std::cout << "resuming the self-training run in " << resume << std::endl;
    return runSelfTraining(std::move(st));
  }
  if (!resume.empty()) {
    // Everything but the length of the run comes from run.json: an option given with --resume
    // would be ignored, so it is refused.
    for (const auto& [name, value] : vm)
      if (!value.defaulted() && name != "resume" && name != "epochs" && name != "stop-after")
        throw app::UsageError(
            "--resume takes the run folder (and --epochs to extend it, --stop-after) only: " +
            std::string(name == "input" ? "the training folders" : "--" + name) +
            " and the other options come from run.json");
    trainer = Trainer::resume(resume, comm);
    if (!vm["epochs"].defaulted()) {
      const int e = app::parseInteger<int>("--epochs", epochs, 1, 1000000);
      if (e < trainer->epochsDone())
        throw app::UsageError("--epochs " + epochs + ": the run in " + resume + " has done " +
                              std::to_string(trainer->epochsDone()) + " epochs already");
      if (root && e != trainer->options().epochs)
        std::cout << "extending " << resume << " from " << trainer->options().epochs << " to " << e
                  << " epochs\n";
      trainer->extendTo(e, "(extended: --resume " + resume + " --epochs " + epochs + ")", progress);
    }
    if (root)
      std::cout << "resuming " << resume << " after epoch " << trainer->epochsDone() << " of "
                << trainer->options().epochs << "\n";
  } else {
    if (data.empty()) throw app::UsageError("no training folder DIR given");
    if (out.empty()) throw app::UsageError("-o/--output RUN_DIR is required");
    {
      std::error_code ec;
      if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
        throw IoError(out, "exists and is not a folder (-o/--output names the run folder)");
      if ((std::filesystem::exists(std::filesystem::path(out) / "run.json", ec) ||
           SelfTrainer::isRunFolder(out)) &&
          !overwrite)
        throw app::UsageError("-o/--output " + out +
                              " holds a training run already: continue it with --resume " + out +
                              ", or replace it with --overwrite");
    }
    if (!val_ids.empty() && !val_data.empty())
      throw app::UsageError("--val and --val-data are exclusive");
    if (val_ids.empty() && val_data.empty())
      throw app::UsageError("give a validation set: --val ids.txt or --val-data DIR");
    if (model.size() != 1 || std::string("ABCDEabcde").find(model[0]) == std::string::npos)
      throw app::UsageError("--model must be one of A, B, C, D, E, not '" + model + "'");
    // KITTI's object types, spelt as in the label files: "car" would train on no label.
    app::checkClassNames(
        "--class", {cls},
        {"Car", "Van", "Truck", "Pedestrian", "Person_sitting", "Cyclist", "Tram", "Misc"});
    TrainerOptions o;
    if (!init.empty()) {  // --model and --filters default to the init model's architecture
      init = app::bestModelOfRunFolder(init);  // a run folder: its best model
      const Model m = loadModel(init);
      const ModelDescription& d = m.network->description();
      if (vm["model"].defaulted() && d.name.size() == 1) model = d.name;
      if (vm["filters"].defaulted() && d.layers.size() > 1)
        filters = std::to_string(d.layers.front().out_channels);
      o.init_model = init;
    }
    if (label_box && init.empty()) throw app::UsageError("--label-box goes with --init");
    if (unlabelled.empty())
      for (const char* name :
           {"rounds", "pseudo-threshold", "ignore-threshold", "unlabelled-weight"})
        if (vm.count(name) && !vm[name].defaulted())
          throw app::UsageError(std::string("--") + name +
                                " goes with --unlabelled (self-training)");
    o.output_box_from_labels = label_box;
    o.command_line = app::commandLine(argc, argv);
    o.class_name = cls;
    o.model = static_cast<char>(std::toupper(static_cast<unsigned char>(model[0])));
    o.hidden_filters = app::parseInteger<int>("--filters", filters, 1, 1024);
    o.l1_lambda = static_cast<float>(app::parseReal("--l1", l1, 0.0, 1e6));
    o.sgd.learning_rate =
        static_cast<float>(app::parseReal("--learning-rate", learning_rate, 1e-12, 10.0));
    o.epochs = app::parseInteger<int>("--epochs", epochs, 1, 1000000);
    o.threads = app::parseThreads("--threads", threads);
    o.seed = app::parseInteger<std::uint64_t>("--seed", seed);
    o.hnm_every = app::parseInteger<int>("--hnm-every", hnm_every, 0);
    o.hnm.per_frame = app::parseInteger<int>("--hnm-per-frame", hnm_per_frame, 0, 100000);
    o.hnm.score_threshold =
        static_cast<float>(app::parseReal("--hnm-threshold", hnm_threshold, -1e6, 1e6));
    o.hnm.max_overlap = app::parseReal("--hnm-max-overlap", hnm_max_overlap, 0.0, 1.0);
    o.positive_fraction =
        static_cast<float>(app::parseReal("--positive-fraction", positive_fraction, 0.0, 0.99));
    o.output_percentile =
        static_cast<float>(app::parseReal("--output-percentile", output_percentile, 0.0, 100.0));
    o.val_every = app::parseInteger<int>("--val-every", val_every, 1);
    o.validation.score_threshold =
        static_cast<float>(app::parseReal("--val-threshold", val_threshold, -1e6, 1e6));
    o.orientations = app::parseInteger<int>("--orientations", orientations, 1, 360);
    o.min_points = app::parseInteger<int>("--min-points", min_points, 0);
    if (!unlabelled.empty()) {
      if (init.empty())
        throw app::UsageError(
            "--unlabelled (self-training) starts from a trained model: give --init");
      if (val_data.empty())
        throw app::UsageError("--unlabelled (self-training) measures each round on --val-data");
      if (!train_ids.empty()) throw app::UsageError("--train does not go with --unlabelled");
      if (comm->size() > 1) throw app::UsageError("self-training runs in one process (no mpirun)");
      SelfTrainingOptions so;
      so.fine_tune = o;
      for (const DataFolder& f : parseDataFolders(app::joinNames(unlabelled)))
        so.unlabelled.push_back(f.path);
      so.rounds = app::parseInteger<int>("--rounds", rounds, 1, 1000);
      so.unlabelled_weight = app::parseReal("--unlabelled-weight", unlabelled_weight, 1e-6, 1e6);
      so.pseudo.positive_threshold =
          static_cast<float>(app::parseReal("--pseudo-threshold", pseudo_threshold, -1e6, 1e6));
      so.pseudo.ignore_threshold = ignore_threshold.empty()
                                       ? loadModel(init).metadata.score_threshold
                                       : static_cast<float>(app::parseReal(
                                             "--ignore-threshold", ignore_threshold, -1e6, 1e6));
      if (so.pseudo.ignore_threshold > so.pseudo.positive_threshold)
        throw app::UsageError("--ignore-threshold " + std::to_string(so.pseudo.ignore_threshold) +
                              " lies above --pseudo-threshold " + pseudo_threshold);
      so.pseudo.threads = o.threads;
      std::vector<DataFolder> labelled;
      std::vector<std::string> inputs, validation;
      try {
        labelled = parseDataFolders(data);
        for (const DataFolder& f : parseDataFolders(val_data)) validation.push_back(f.path);
      } catch (const std::invalid_argument& e) {
        throw app::UsageError(std::string("--data: ") + e.what());
      }
      for (const DataFolder& f : labelled) inputs.push_back(f.path);
      inputs.insert(inputs.end(), validation.begin(), validation.end());
      inputs.insert(inputs.end(), so.unlabelled.begin(), so.unlabelled.end());
      app::refuseOutputOverInput("-o/--output", out, inputs);
      for (const std::string& u : so.unlabelled)
        for (const std::string& v : validation)
          if (std::filesystem::exists(u) && std::filesystem::exists(v) &&
              std::filesystem::equivalent(u, v))
            throw app::UsageError("--unlabelled " + u +
                                  " is a --val-data folder: validation "
                                  "frames are never pseudo-labelled");
      std::cout << "self-training " << cls << " from " << init << ": up to " << so.rounds
                << " rounds on " << so.unlabelled.size()
                << " unlabelled folder(s); labels at score >= " << so.pseudo.positive_threshold
                << ", ignored from " << so.pseudo.ignore_threshold << std::endl;
      return runSelfTraining(std::make_unique<SelfTrainer>(so, labelled, validation, out));
    }
    std::vector<DataFolder> folders;
    try {
      folders = parseDataFolders(data);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(std::string("--data: ") + e.what());
    }
    // The run folder is not a data folder: its checkpoint and PNGs would go into the data set.
    {
      std::vector<std::string> inputs;
      for (const DataFolder& f : folders) inputs.push_back(f.path);
      if (!val_data.empty())
        for (const DataFolder& f : parseDataFolders(val_data)) inputs.push_back(f.path);
      app::refuseOutputOverInput("-o/--output", out, inputs);
    }
    std::optional<std::vector<std::string>> tids, vids;
    if (!train_ids.empty()) tids = readIdList(train_ids);
    if (!val_ids.empty()) vids = readIdList(val_ids);
    if (tids && tids->empty()) throw IoError(train_ids, "lists no frame ids");
    if (vids && vids->empty()) throw IoError(val_ids, "lists no frame ids");
    if (tids && vids)
      for (const auto& id : *vids)
        if (std::find(tids->begin(), tids->end(), id) != tids->end())
          throw app::UsageError("frame " + id + " is in both --train and --val");
    // An id of a --train / --val list that no folder holds: the list file is what to fix.
    const auto loadListed = [&](const std::optional<std::vector<std::string>>& ids,
                                const std::string& list, const char* what) {
      try {
        return TrainingSet::load(folders, cls, ids, what);
      } catch (const TrainingDataError& e) {
        if (ids && std::string(e.what()).find(" id list: ") != std::string::npos)
          throw IoError(list, e.what());
        throw;
      }
    };
    TrainingSet training = loadListed(tids, train_ids, "training");
    std::vector<TrainingSet> validation;
    if (vids) {
      validation.push_back(loadListed(vids, val_ids, "validation"));
    } else {
      for (const DataFolder& f : parseDataFolders(val_data))
        validation.push_back(TrainingSet::load({DataFolder{f.path, 1.0}}, cls, {}, "validation"));
    }
    // Frames dropped for a missing cloud are named (the count alone hid them).
    const auto nameMissing = [&](const TrainingSet& set, const char* what) {
      if (root)
        for (const std::string& label : set.missingClouds())
          app::printWarning(label +
                            ": a label file without its point cloud (velodyne/): frame "
                            "left out of the " +
                            what + " set");
    };
    nameMissing(training, "training");
    for (const TrainingSet& v : validation) nameMissing(v, "validation");
    if (root) std::cout << "reading " << training.frames().size() << " training frames ...\n";
    trainer = std::make_unique<Trainer>(o, std::move(training), std::move(validation), out, comm);
    if (root) {
      const ObjectBox& b = trainer->metadata().box;
      const ObjectBox& ob = trainer->metadata().detectionBox();
      const KernelSize rf = trainer->network().receptiveField();
      std::printf(
          "%s Model %c, %d filters: box %.2f x %.2f x %.2f m (%.0fth percentile; detections "
          "report %.2f x %.2f x %.2f m), receptive field "
          "%dx%dx%d, %zu parameters; %zu positives (%zu labels with < %d points skipped), %zu "
          "random negatives; %d process(es)\n",
          cls.c_str(), o.model, o.hidden_filters, b.length, b.width, b.height, o.percentile,
          ob.length, ob.width, ob.height, rf.x, rf.y, rf.z, trainer->network().parameterCount(),
          trainer->numPositives(), trainer->skippedLabels(), o.min_points,
          trainer->numExamples() - trainer->numPositives(), comm->size());
      std::fflush(stdout);
    }
  }
  trainer->train(progress, stop > 0 ? stop : -1);
  app::endProgressLine();
  if (root) {
    const std::string dir = trainer->runDir();
    std::cout << "done: " << trainer->epochsDone() << " of " << trainer->options().epochs
              << " epochs; best epoch " << trainer->bestEpoch() << " -> " << dir
              << "/best.v3dmodel, last -> " << dir << "/last.v3dmodel, log " << dir << "/log.csv\n";
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_train", argc, argv, run); }
