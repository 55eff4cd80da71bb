// SelfTrainer: adapts a trained class model to scans nobody labelled (self-training, as
// cross-domain 3D detection work does it).  Each round
//  1. runs the current model over the unlabelled scans and writes them as pseudo-labelled
//     KITTI frames (pseudo_labels.h): confident detections become labels, uncertain ones
//     DontCare regions (no negatives there), the rest is background;
//  2. fine-tunes the current model (Trainer, TrainerOptions::init_model) on the labelled
//     training folders plus those frames;
//  3. measures the fine-tuned model on each validation set -- the camera's view, every
//     detection above -1, moderate AP_11 at actual recall levels with a bootstrap interval over
//     frames (image-plane 2D, bird's-eye view, 3D);
//  4. keeps the round only if the first validation set's 2D AP rose above that of the model it
//     started from; the rounds stop at the first that does not (or after `rounds`).
// Round 0 is the start model's measurement.  The run folder holds one folder per round
// (round_NN/: pseudo/, train/, model.v3dmodel, round.json), best.v3dmodel (the last kept
// round's model, or the start model), report.json and report.md (paths relative to the current
// directory); an interrupted run resumes where it stopped: finished rounds are read back, a
// round's finished pseudo-labels are kept, its fine-tuning resumes from its checkpoint.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/training/pseudo_labels.h"
#include "pcl_vote3deep/training/trainer.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

struct SelfTrainingOptions {
  /// Each round's fine-tuning; init_model is the start model (required), command_line is
  /// recorded in every round's model.
  TrainerOptions fine_tune;
  std::vector<std::string> unlabelled;  ///< folders of unlabelled scans (listUnlabelledScans)
  double unlabelled_weight = 1.0;       ///< sampling weight of the pseudo-labelled frames
  int rounds = 3;                       ///< at most this many rounds
  PseudoLabelOptions pseudo;
  int bootstrap_resamples = 1000;  ///< for the validation figures' intervals (>= 1)
  double confidence = 0.9;         ///< their coverage
};

/// A model's figures on one validation set: moderate AP_11 at actual recall levels (percent),
/// every detection above -1, with the bootstrap interval over frames.
struct SelfTrainingFigures {
  std::string set;  ///< the validation folder
  int n_gt = 0, n_detections = 0;
  double ap_2d = 0, ap_2d_low = 0, ap_2d_high = 0;
  double ap_bev = 0, ap_bev_low = 0, ap_bev_high = 0;
  double ap_3d = 0;
};

/// One round's record (round.json).
struct SelfTrainingRound {
  int round = 0;                           ///< 0: the start model
  std::string model;                       ///< its model file
  std::string pseudo_labels;               ///< the pseudo-labelled frames' folder ("" for round 0)
  std::string training_run;                ///< the fine-tuning's run folder ("" for round 0)
  PseudoLabelCounts counts;                ///< of this round's pseudo-labels
  std::vector<PseudoLabelCounts> sources;  ///< ... per unlabelled folder, in options' order
  std::vector<SelfTrainingFigures> validation;  ///< per validation set
  bool kept = false;                            ///< round 0: true
  double seconds = 0;  ///< wall time of the round (of the session that finished it)
};

/// What the progress callback sees.
struct SelfTrainingProgress {
  /// "pseudo-labels" (done/total scans), "training" (`training` set), "evaluation" or "round"
  /// (`record` set: a round finished, or -- `resumed` -- was found finished in the run folder).
  const char* phase = "pseudo-labels";
  int round = 0, rounds = 0;
  std::size_t done = 0, total = 0;
  const TrainingProgress* training = nullptr;
  const SelfTrainingRound* record = nullptr;
  bool resumed = false;
};

class SelfTrainer {
 public:
  using ProgressCallback = std::function<void(const SelfTrainingProgress&)>;

  /// A new run in run_dir.  Checks everything before any work and throws: std::invalid_argument
  /// for bad options or a start model of another class (naming the file), ModelFileError for an
  /// unreadable start model, TrainingDataError naming the folder or file for bad training,
  /// validation or unlabelled data (an empty or missing folder, an unreadable or empty scan, a
  /// scan that is one of the validation frames' clouds, a validation set without the class).
  SelfTrainer(const SelfTrainingOptions& options, std::vector<DataFolder> labelled,
              std::vector<std::string> validation, const std::string& run_dir);

  /// Continues the run in run_dir (its selftrain.json).  Throws TrainingDataError if run_dir
  /// holds no self-training run.
  static std::unique_ptr<SelfTrainer> resume(const std::string& run_dir);
  /// Whether run_dir holds a self-training run.
  static bool isRunFolder(const std::string& run_dir);

  /// Runs the rounds not yet finished; returns the rounds finished in this call.
  int run(const ProgressCallback& progress = nullptr);

  const SelfTrainingOptions& options() const { return options_; }
  const std::string& runDir() const { return run_dir_; }
  /// Finished rounds, round 0 first.
  const std::vector<SelfTrainingRound>& rounds() const { return rounds_; }
  /// Whether the run is over (a round did not raise the figure, or every round ran), and why.
  bool finished() const { return !stop_reason_.empty(); }
  const std::string& stopReason() const { return stop_reason_; }
  /// run_dir/best.v3dmodel.
  std::string bestModel() const;

 private:
  SelfTrainer() = default;
  void load();  ///< data and scans from options_ / folders (checks them)
  void measure(const Model& model, SelfTrainingRound& record, const ProgressCallback& progress);
  void writeReports() const;
  std::string roundDir(int round) const;

  SelfTrainingOptions options_;
  std::vector<DataFolder> labelled_;
  std::vector<std::string> validation_folders_;
  std::string run_dir_;
  std::vector<TrainingSet> validation_;
  std::vector<std::vector<UnlabelledScan>> scans_;  ///< per unlabelled folder
  KittiCalibration reference_;  ///< the first training frame's: the views of whole scans
  std::vector<SelfTrainingRound> rounds_;
  std::string stop_reason_;
};

}  // namespace pcl_vote3deep
