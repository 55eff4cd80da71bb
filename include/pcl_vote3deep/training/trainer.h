// Trainer: the paper's training procedure (sections IV, V-C) for one class model.
//
//  1. the class's fixed box = 95th percentile of the training labels (percentileClassBox); the
//     network (Model A-E, He initialisation from the seed) gets the receptive field of that box;
//  2. positives = crops around every labelled object with enough points, cut in its bin's grid
//     (CropExtractor), augmented afresh every epoch; random negatives, as many as the
//     positives, at locations overlapping no positive;
//  3. every epoch: the examples (each repeated by its folder's weight) shuffled, batches of 16,
//     the examples of a batch on the threads (one example per thread) -- and with an MPI
//     Communicator split across processes -- each with the hinge loss (eq. 4) at the crop's
//     centre cell plus the L1 activation penalty, gradients summed in example order (then across
//     processes), averaged over the batch; one SgdOptimizer step (momentum, weight decay, bias
//     projection);
//  4. every hnm_every epochs, hard negative mining over the training frames (split across
//     processes) adds the top false positives of each frame;
//  5. every val_every epochs (and after the last), validation AP on each validation set; the
//     best epoch's model (first set's image-plane moderate AP) is kept as best.v3dmodel, the last
//     as last.v3dmodel;
//  6. after every epoch an atomic checkpoint (weights, optimiser state, mined negatives, history)
//     in the run folder; resume() continues from it exactly.
// Randomness comes only from the seed, mixed with epoch and example position (mixSeed), so a run
// is reproducible byte for byte, independent of the thread count, and resumable exactly.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/training/communicator.h"
#include "pcl_vote3deep/training/crop_extractor.h"
#include "pcl_vote3deep/training/detection_validation.h"
#include "pcl_vote3deep/training/hard_negative_miner.h"
#include "pcl_vote3deep/training/sgd_optimizer.h"
#include "pcl_vote3deep/training/training_set.h"

namespace pcl_vote3deep {

struct TrainerOptions {
  std::string class_name = "Car";
  char model = 'B';        ///< Table I model A-E
  int hidden_filters = 8;  ///< maps of the hidden layers
  float l1_lambda = 0.0f;  ///< L1 activation penalty weight (Table III: 0, 1e-3, 1e-2, 1e-1)
  int epochs = 100;
  int batch_size = 16;
  SgdOptions sgd;  ///< momentum 0.9, lr 1e-3, weight decay 1e-4
  std::uint64_t seed = 1;
  int threads = 0;          ///< 0: OpenMP's default
  int hnm_every = 10;       ///< epochs between hard negative mining rounds (0: never)
  HardNegativeOptions hnm;  ///< per_frame = 10
  /// Each epoch draws the positives (freshly augmented) often enough to make at least this
  /// fraction of its examples (0: each example once, the paper's; it balances only the first
  /// epochs, before mining adds negatives).  Mining 10-50 negatives per frame on a few hundred
  /// frames outnumbers a few hundred pedestrians 30:1, and the hinge loss then drives every
  /// score below the detection threshold.
  float positive_fraction = 0.0f;
  int val_every = 5;  ///< epochs between validations (the last epoch always validates)
  ValidationOptions validation;
  int orientations = 4;  ///< bins over the span (4 over pi = 8 over 2 pi)
  float cell_size = kDefaultCellSize;
  int min_points = 5;        ///< points inside a label's box for it to become a positive
  float percentile = 95.0f;  ///< of the training labels' dimensions -> the class box
  /// ... -> the box detections report (ModelMetadata::output_box); 0: the class box itself.
  float output_percentile = 50.0f;
  /// How the run was started (e.g. the app's command line), recorded in the models' provenance
  /// beside the source version; empty: not recorded.
  std::string command_line;
  /// Fine-tuning: the model file whose network (weights and architecture) and boxes (fixed and
  /// reported) the run starts from, instead of He initialisation and the training labels'
  /// percentiles (empty: the paper's).  Its class and cell size must be this run's, its network
  /// the one `model` and `hidden_filters` build for its box.  The run folder keeps a copy
  /// (init.v3dmodel) that resume() reads.  With mining on, a round runs before the first epoch.
  std::string init_model;
  /// Fine-tuning on labels drawn by another convention than the init model's (e.g. simulated
  /// labels redrawn as KITTI's annotators draw them): the detections report the training
  /// labels' output_percentile box instead of the init model's reported box.  The fixed box
  /// (the network's receptive field) stays the init model's.  Ignored without init_model.
  bool output_box_from_labels = false;
};

/// One epoch's figures (one CSV row).
struct EpochRecord {
  int epoch = 0;                       ///< 1-based
  double loss = 0, hinge = 0, l1 = 0;  ///< mean per example
  double accuracy = 0;                 ///< fraction of examples on the right side of 0
  std::size_t examples = 0, positives = 0, negatives = 0, mined = 0;
  double examples_per_s = 0, seconds = 0;
  std::vector<double> sparsity;  ///< per hidden layer: mean fraction of non-zero activations
  std::vector<ValidationResult> validation;  ///< per validation set (empty if not validated)
  /// Negatives added after this epoch (fine-tuning: epoch 1's also counts the round mined
  /// before it).
  std::size_t mined_added = 0;
  double hnm_seconds = 0, validation_seconds = 0;
};

/// What the progress callback sees (after every batch and after every epoch).
struct TrainingProgress {
  int epoch = 0, epochs = 0;
  std::size_t batch = 0, batches = 0;
  double loss = 0, hinge = 0, l1 = 0;  ///< running means of this epoch
  double examples_per_s = 0;
  const char* phase = "train";          ///< "train", "mining", "validation", "epoch"
  const EpochRecord* record = nullptr;  ///< set when phase is "epoch"
};

class Trainer {
 public:
  using ProgressCallback = std::function<void(const TrainingProgress&)>;

  /// A new run in run_dir (created; existing checkpoints there are overwritten).  Reads every
  /// training frame, computes the class box, builds the network and the initial examples.
  /// Throws TrainingDataError (bad data: unreadable clouds, a label outside its cloud, a class
  /// with no usable examples, an empty validation set), ModelFileError (an unreadable
  /// init_model) or std::invalid_argument (options, an init_model of another class, cell size
  /// or architecture), all before any training.
  Trainer(const TrainerOptions& options, TrainingSet training, std::vector<TrainingSet> validation,
          const std::string& run_dir, Communicator::Ptr comm = nullptr);

  /// Resumes the run in run_dir from its checkpoint (options and data as saved there; data
  /// re-read from the same folders).  Throws TrainingDataError if there is no valid checkpoint.
  static std::unique_ptr<Trainer> resume(
      const std::string& run_dir, Communicator::Ptr comm,
      const std::vector<TrainingSet>* validation_override = nullptr);

  /// Raises the run's last epoch to `epochs` (a finished run goes on; the paper trains 100
  /// epochs, a shorter run can be extended to them).  The extended run is the run that was
  /// started with `epochs` from the start: a run that ended on a mining epoch skipped that
  /// round (no mining after the last epoch), so it is done here.  `note` is appended to the
  /// recorded command line (provenance).  Throws std::invalid_argument if `epochs` is below
  /// the epochs done.
  void extendTo(int epochs, const std::string& note, const ProgressCallback& progress = nullptr);

  /// Trains until the last epoch, or until max_epochs more epochs were done (-1: no limit).
  /// Returns the number of epochs done in this call.
  int train(const ProgressCallback& progress = nullptr, int max_epochs = -1);

  const TrainerOptions& options() const { return options_; }
  int epochsDone() const { return epoch_; }
  const Network& network() const { return *net_; }
  const ModelMetadata& metadata() const { return metadata_; }
  const std::vector<EpochRecord>& history() const { return history_; }
  std::size_t numExamples() const { return examples_.size(); }
  std::size_t numPositives() const;
  std::size_t skippedLabels() const { return skipped_labels_; }
  const std::string& runDir() const { return run_dir_; }
  int bestEpoch() const { return best_epoch_; }

  /// The options and data as JSON (run.json in the run folder).
  std::string optionsJson() const;

  /// Runs one epoch's forward/backward passes over examples [first, first + count) of the
  /// current example list without updating anything (benchmarks): returns examples/s.
  double benchmarkForwardBackward(std::size_t count);
  /// One hard-negative-mining pass over the first `frames` training frames (benchmarks): returns
  /// seconds; the mined examples are discarded.
  double benchmarkMining(int frames);

 private:
  Trainer() = default;
  /// Boxes, network, extractor, optimiser and the initial examples; `init` (fine-tuning): the
  /// model whose boxes and architecture the run takes (its weights are set by the caller).
  void prepare(const Model* init = nullptr);
  void runEpoch(const ProgressCallback& progress, EpochRecord& rec);
  void mine(const ProgressCallback& progress, EpochRecord& rec);
  void validate(const ProgressCallback& progress, EpochRecord& rec);
  void writeCheckpoint() const;
  void readCheckpoint();
  void writeLogs() const;
  Model currentModel() const;
  std::string provenance() const;

  TrainerOptions options_;
  TrainingSet training_;
  std::vector<TrainingSet> validation_;
  std::string run_dir_;
  Communicator::Ptr comm_;
  Network::Ptr net_;
  ModelMetadata metadata_;
  std::unique_ptr<CropExtractor> extractor_;
  std::unique_ptr<SgdOptimizer> optimizer_;
  std::vector<TrainingExample> examples_;
  std::size_t skipped_labels_ = 0;
  int epoch_ = 0;
  std::vector<EpochRecord> history_;
  double best_ap_ = -1.0;
  int best_epoch_ = 0;
  std::string init_provenance_;  ///< the init model's provenance (fine-tuning), recorded in ours
};

}  // namespace pcl_vote3deep
