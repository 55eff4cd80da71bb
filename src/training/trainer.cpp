// Trainer: the training loop -- the examples of a run, epochs of SGD, hard negative mining and
// validation rounds (checkpoints and resume: trainer_checkpoint.cpp; logs and curves:
// trainer_logs.cpp).
#include "pcl_vote3deep/training/trainer.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "example_encoding.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/training/class_box.h"
#include "pcl_vote3deep/training/hinge_loss.h"
#include "pcl_vote3deep/training/source_version.h"
#include "run_folder.h"
#include "trainer_json.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Throws std::invalid_argument if `init` cannot start a run with options `o`.
void checkInitModel(const Model& init, const TrainerOptions& o) {
  if (init.metadata.class_name != o.class_name)
    throw std::invalid_argument("Trainer: init model " + o.init_model + " detects " +
                                init.metadata.class_name + ", not " + o.class_name);
  if (std::abs(init.metadata.cell_size - o.cell_size) > 1e-6f)
    throw std::invalid_argument("Trainer: init model " + o.init_model + " has " +
                                std::to_string(init.metadata.cell_size) + " m cells, not " +
                                std::to_string(o.cell_size));
}

void validateOptions(const TrainerOptions& o) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("Trainer: " + m); };
  if (o.epochs < 1) bad("epochs must be >= 1");
  if (o.batch_size < 1) bad("batch size must be >= 1");
  if (o.hidden_filters < 1) bad("hidden filters must be >= 1");
  if (!(o.l1_lambda >= 0.0f) || !std::isfinite(o.l1_lambda)) bad("L1 weight must be >= 0");
  if (!(o.output_percentile >= 0.0f && o.output_percentile <= 100.0f))
    bad("output percentile must be in [0, 100]");
  if (o.hnm_every < 0) bad("hnm_every must be >= 0");
  if (!(o.positive_fraction >= 0.0f && o.positive_fraction < 1.0f))
    bad("positive fraction must be in [0, 1)");
  if (o.hnm.per_frame < 0) bad("hnm per frame must be >= 0");
  if (o.val_every < 1) bad("val_every must be >= 1");
  if (o.min_points < 0) bad("min_points must be >= 0");
  if (o.threads < 0) bad("threads must be >= 0");
  SgdOptimizer check(o.sgd);  // throws on bad SGD settings
  (void)check;
  OrientationBins bins(o.orientations);
  (void)bins;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Trainer::Trainer(const TrainerOptions& options, TrainingSet training,
                 std::vector<TrainingSet> validation, const std::string& run_dir,
                 Communicator::Ptr comm)
    : options_(options),
      training_(std::move(training)),
      validation_(std::move(validation)),
      run_dir_(run_dir),
      comm_(comm ? comm : std::make_shared<SingleProcessCommunicator>()) {
  validateOptions(options_);
  if (validation_.empty()) throw TrainingDataError("validation set is empty: no validation data");
  for (std::size_t i = 0; i < validation_.size(); ++i)
    if (validation_[i].objectCount() == 0)
      throw TrainingDataError("validation set " + std::to_string(i + 1) + " (" +
                              validation_[i].folders().front().path + ") has no " +
                              options_.class_name + " labels");
  if (options_.init_model.empty()) {
    prepare();
    net_->initializeHe(static_cast<std::uint32_t>(mixSeed(options_.seed, 0x4845)));
  } else {
    const Model init = loadModel(options_.init_model);
    prepare(&init);
    net_->setFlatParameters(init.network->flatParameters());
  }
  if (comm_->rank() == 0) {
    fs::create_directories(run_dir_);
    const fs::path copy = fs::path(run_dir_) / kInitModelFile;  // resume() reads it
    if (!options_.init_model.empty() &&
        !(fs::exists(copy) && fs::equivalent(options_.init_model, copy)))
      fs::copy_file(options_.init_model, copy, fs::copy_options::overwrite_existing);
    writeWholeFileAtomic((fs::path(run_dir_) / kRunFile).string(), optionsJson());
  }
}

void Trainer::prepare(const Model* init) {
  // Class box from the training labels (or the init model), network for its receptive field.
  std::vector<OrientedBox> all;
  for (const TrainingFrame& f : training_.frames())
    all.insert(all.end(), f.objects.begin(), f.objects.end());
  if (all.empty())
    throw TrainingDataError("training set has no " + options_.class_name +
                            " labels: no positive examples");
  if (init) {
    checkInitModel(*init, options_);
    init_provenance_ = init->metadata.provenance;
  }
  const ObjectBox box = init ? init->metadata.box : percentileClassBox(all, options_.percentile);
  const ModelDescription desc =
      paperModel(options_.model, box, options_.cell_size, options_.hidden_filters);
  if (init && !(desc == init->network->description()))
    throw std::invalid_argument("Trainer: init model " + options_.init_model +
                                " is not the Model " + std::string(1, options_.model) + " with " +
                                std::to_string(options_.hidden_filters) +
                                " filters these options build for its box");
  net_ = std::make_shared<Network>(desc);
  metadata_ = ModelMetadata();
  metadata_.class_name = options_.class_name;
  metadata_.cell_size = options_.cell_size;
  metadata_.box = box;
  if (init && !options_.output_box_from_labels)
    metadata_.output_box = init->metadata.output_box;
  else if (options_.output_percentile > 0.0f)
    metadata_.output_box = percentileClassBox(all, options_.output_percentile);
  metadata_.orientation_bins = options_.orientations;
  metadata_.score_threshold = 0.0f;
  const OrientationBins bins(options_.orientations);
  metadata_.orientation_span = static_cast<float>(bins.span());
  extractor_ =
      std::make_unique<CropExtractor>(options_.cell_size, net_->receptiveField(), bins, box);
  optimizer_ = std::make_unique<SgdOptimizer>(options_.sgd);

  // Positives and as many random negatives, frame by frame.
  examples_.clear();
  skipped_labels_ = 0;
  std::vector<TrainingExample> negatives;
  for (std::size_t fi = 0; fi < training_.frames().size(); ++fi) {
    const TrainingFrame& f = training_.frames()[fi];
    pcl::PointCloud<pcl::PointXYZI> cloud;
    loadTrainingCloud(f.cloud_path, cloud);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
    for (const auto& p : cloud.points) {
      lo = lo.cwiseMin(p.getVector3fMap());
      hi = hi.cwiseMax(p.getVector3fMap());
    }
    for (std::size_t k = 0; k < f.objects.size(); ++k) {
      const Eigen::Vector3f c = f.objects[k].center();
      if ((c.array() < lo.array() - 2.0f).any() || (c.array() > hi.array() + 2.0f).any()) {
        std::ostringstream m;
        m << f.label_path << ":" << f.object_lines[k] << ": " << options_.class_name
          << " label centred at (" << c.x() << ", " << c.y() << ", " << c.z()
          << ") m (velodyne frame) lies outside the point cloud " << f.cloud_path << " (x "
          << lo.x() << ".." << hi.x() << ", y " << lo.y() << ".." << hi.y() << ", z " << lo.z()
          << ".." << hi.z() << "); wrong calibration or label?";
        throw TrainingDataError(m.str());
      }
    }
    const auto view = cameraViewCloud(cloud, f.calibration);
    int skipped = 0;
    auto pos = extractor_->positives(*view, f, static_cast<int>(fi), options_.min_points, &skipped);
    skipped_labels_ += static_cast<std::size_t>(skipped);
    auto neg =
        extractor_->randomNegatives(*view, f, static_cast<int>(fi), static_cast<int>(pos.size()),
                                    mixSeed(options_.seed, 0x4E45, fi));
    for (auto& e : pos) examples_.push_back(std::move(e));
    for (auto& e : neg) negatives.push_back(std::move(e));
  }
  if (examples_.empty())
    throw TrainingDataError("training set: no " + options_.class_name +
                            " label has >= " + std::to_string(options_.min_points) +
                            " points inside its box: no positive examples");
  for (auto& e : negatives) examples_.push_back(std::move(e));
}

std::size_t Trainer::numPositives() const {
  return static_cast<std::size_t>(std::count_if(
      examples_.begin(), examples_.end(), [](const TrainingExample& e) { return e.label > 0; }));
}

Model Trainer::currentModel() const {
  Model m;
  m.metadata = metadata_;
  m.metadata.provenance = provenance();
  m.network = std::make_shared<Network>(*net_);
  return m;
}

std::string Trainer::provenance() const {
  json opts = options_;
  opts.erase("threads");  // results do not depend on it (tested): keep models comparable
  opts.erase("command_line");
  json j{{"trainer", "vote3deep_train"},
         {"options", opts},
         {"command", options_.command_line},
         {"source_version", sourceVersion()},
         {"library_version", libraryVersion()},
         {"training", trainingSetJson(training_)},
         {"training_frames", training_.frames().size()},
         {"positives", numPositives()},
         {"epochs_done", epoch_},
         {"best_epoch", best_epoch_}};
  if (!init_provenance_.empty()) j["init_model_provenance"] = init_provenance_;
  if (!history_.empty() && !history_.back().validation.empty()) {
    json v = json::array();
    for (const auto& r : history_.back().validation)
      v.push_back(json{{"ap_image_moderate", r.ap_image}, {"ap_3d_moderate", r.ap_3d}});
    j["last_validation"] = v;
  }
  return j.dump();
}

void Trainer::extendTo(int epochs, const std::string& note, const ProgressCallback& progress) {
  if (epochs < epoch_)
    throw std::invalid_argument("Trainer::extendTo: the run in " + run_dir_ + " has done " +
                                std::to_string(epoch_) + " epochs, more than " +
                                std::to_string(epochs));
  const int old_end = options_.epochs;
  if (epochs == old_end) return;
  options_.epochs = epochs;
  if (!note.empty()) options_.command_line += " " + note;
  // The round a run ending here skipped (train() mines only before a further epoch).
  // (epochs > old_end here: equal returned above, smaller than epoch_ <= old_end threw.)
  if (epoch_ == old_end && options_.hnm_every > 0 && epoch_ % options_.hnm_every == 0 &&
      options_.hnm.per_frame > 0 && !history_.empty())
    mine(progress, history_.back());
  if (comm_->rank() == 0) {
    writeWholeFileAtomic((fs::path(run_dir_) / kRunFile).string(), optionsJson());
    writeCheckpoint();
    writeLogs();
  }
  comm_->barrier();
}

int Trainer::train(const ProgressCallback& progress, int max_epochs) {
  int done = 0;
  while (epoch_ < options_.epochs && (max_epochs < 0 || done < max_epochs)) {
    EpochRecord rec;
    rec.epoch = epoch_ + 1;
    // Fine-tuning: the init model is trained already, so its false positives are mined before
    // the first epoch (random negatives alone would unlearn them); recorded with epoch 1.
    if (epoch_ == 0 && !options_.init_model.empty() && options_.hnm_every > 0 &&
        options_.hnm.per_frame > 0)
      mine(progress, rec);
    runEpoch(progress, rec);
    ++epoch_;
    if (epoch_ % options_.val_every == 0 || epoch_ == options_.epochs) validate(progress, rec);
    if (options_.hnm_every > 0 && epoch_ % options_.hnm_every == 0 && epoch_ < options_.epochs &&
        options_.hnm.per_frame > 0)
      mine(progress, rec);
    history_.push_back(rec);
    if (comm_->rank() == 0) {
      const Model m = currentModel();
      saveModel((fs::path(run_dir_) / "last.v3dmodel").string(), *m.network, m.metadata);
      writeCheckpoint();
      writeLogs();
    }
    comm_->barrier();
    if (progress) {
      TrainingProgress p;
      p.epoch = epoch_;
      p.epochs = options_.epochs;
      p.loss = rec.loss;
      p.hinge = rec.hinge;
      p.l1 = rec.l1;
      p.examples_per_s = rec.examples_per_s;
      p.phase = "epoch";
      p.record = &history_.back();
      progress(p);
    }
    ++done;
  }
  return done;
}

void Trainer::runEpoch(const ProgressCallback& progress, EpochRecord& rec) {
  const auto t0 = std::chrono::steady_clock::now();
  const int epoch = epoch_ + 1;
  // The epoch's example list: each example repeated by its folder's weight (positives boosted
  // to positive_fraction of the list), shuffled.
  auto frameWeight = [&](std::size_t i) {
    return training_.frames()[static_cast<std::size_t>(examples_[i].frame)].weight;
  };
  double pos_w = 0.0, neg_w = 0.0;
  for (std::size_t i = 0; i < examples_.size(); ++i)
    (examples_[i].label > 0 ? pos_w : neg_w) += frameWeight(i);
  double boost = 1.0;
  const double f = options_.positive_fraction;
  if (f > 0.0 && pos_w > 0.0 && neg_w > 0.0) boost = std::max(1.0, f * neg_w / ((1.0 - f) * pos_w));
  std::vector<std::uint32_t> order;
  order.reserve(examples_.size());
  for (std::size_t i = 0; i < examples_.size(); ++i) {
    const double w = frameWeight(i) * (examples_[i].label > 0 ? boost : 1.0);
    int copies = static_cast<int>(std::floor(w));
    const double frac = w - copies;
    if (frac > 0.0) {
      const double u = static_cast<double>(mixSeed(options_.seed, 0x5745, epoch, i) >> 11) *
                       (1.0 / 9007199254740992.0);
      if (u < frac) ++copies;
    }
    for (int c = 0; c < copies; ++c) order.push_back(static_cast<std::uint32_t>(i));
  }
  std::mt19937_64 shuffle_rng(mixSeed(options_.seed, 0x5348, epoch));
  std::shuffle(order.begin(), order.end(), shuffle_rng);

  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  const std::size_t B = static_cast<std::size_t>(options_.batch_size);
  const std::size_t n_hidden = net_->numLayers() - 1;
  std::vector<NetworkGradients> slot(B, NetworkGradients(*net_));
  NetworkGradients batch(*net_);
  // Per example: loss, hinge, l1, correct, sparsity per hidden layer.
  const std::size_t stat_width = 4 + n_hidden;
  std::vector<double> ex_stats(B * stat_width);
  std::vector<double> epoch_sums(stat_width, 0.0);
  const int rank = comm_->rank(), size = comm_->size();
  const std::size_t batches = (order.size() + B - 1) / B;
  std::exception_ptr failure;
  for (std::size_t b = 0; b < batches; ++b) {
    const std::size_t first = b * B, count = std::min(B, order.size() - first);
    std::fill(ex_stats.begin(), ex_stats.end(), 0.0);
    // This process's examples of the batch: positions j with j % size == rank.
    std::vector<std::size_t> mine_pos;
    for (std::size_t j = 0; j < count; ++j)
      if (static_cast<int>(j % static_cast<std::size_t>(size)) == rank) mine_pos.push_back(j);
    const int n_mine = static_cast<int>(mine_pos.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int q = 0; q < n_mine; ++q) {
      try {
        const std::size_t j = mine_pos[static_cast<std::size_t>(q)];
        const std::size_t pos = first + j;
        const TrainingExample& ex = examples_[order[pos]];
        CellCoord centre;
        const SparseFeatureGrid grid =
            extractor_->features(ex, mixSeed(options_.seed, 0x4147, epoch, pos), centre);
        NetworkCache cache;
        std::vector<LayerStats> stats;
        const std::vector<float> s = net_->forwardTrainAt(grid, {centre}, cache, &stats);
        std::vector<float> g(1);
        const float h = hingeLoss(s[0], ex.label, &g[0]);
        NetworkGradients& gr = slot[j];
        gr.setZero();
        const float pen = net_->backwardAt(cache, g, gr, options_.l1_lambda);
        double* st = &ex_stats[j * stat_width];
        st[0] = h + pen;
        st[1] = h;
        st[2] = pen;
        st[3] = (s[0] > 0.0f) == (ex.label > 0) ? 1.0 : 0.0;
        for (std::size_t l = 0; l < n_hidden; ++l) st[4 + l] = stats[l].fraction_nonzero;
      } catch (...) {
#pragma omp critical(vote3deep_trainer_failure)
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    // Sum in example order, then across processes; mean over the batch.
    batch.setZero();
    for (std::size_t j : mine_pos) batch.add(slot[j]);
    comm_->allReduceSum(batch.values().data(), batch.size());
    comm_->allReduceSum(ex_stats.data(), ex_stats.size());
    batch.scale(1.0f / static_cast<float>(count));
    optimizer_->step(*net_, batch);
    for (std::size_t j = 0; j < count; ++j)
      for (std::size_t k = 0; k < stat_width; ++k) epoch_sums[k] += ex_stats[j * stat_width + k];
    if (progress && rank == 0 && (b % 8 == 7 || b + 1 == batches)) {
      TrainingProgress p;
      p.epoch = epoch;
      p.epochs = options_.epochs;
      p.batch = b + 1;
      p.batches = batches;
      const double n = static_cast<double>(first + count);
      p.loss = epoch_sums[0] / n;
      p.hinge = epoch_sums[1] / n;
      p.l1 = epoch_sums[2] / n;
      p.examples_per_s = n / std::max(1e-9, secondsSince(t0));
      progress(p);
    }
  }
  const double n = std::max<double>(1.0, static_cast<double>(order.size()));
  rec.examples = order.size();
  rec.loss = epoch_sums[0] / n;
  rec.hinge = epoch_sums[1] / n;
  rec.l1 = epoch_sums[2] / n;
  rec.accuracy = epoch_sums[3] / n;
  for (std::size_t l = 0; l < n_hidden; ++l) rec.sparsity.push_back(epoch_sums[4 + l] / n);
  for (const TrainingExample& e : examples_) {
    if (e.label > 0)
      ++rec.positives;
    else
      ++rec.negatives;
    if (e.source == ExampleSource::kMinedNegative) ++rec.mined;
  }
  rec.seconds = secondsSince(t0);
  rec.examples_per_s = static_cast<double>(order.size()) / std::max(1e-9, rec.seconds);
}

void Trainer::mine(const ProgressCallback& progress, EpochRecord& rec) {
  const auto t0 = std::chrono::steady_clock::now();
  const Model model = currentModel();
  HardNegativeOptions ho = options_.hnm;
  ho.threads = options_.threads;
  const int rank = comm_->rank(), size = comm_->size();
  ByteWriter w;
  const int n_frames = static_cast<int>(training_.frames().size());
  std::uint32_t n_local = 0;
  std::vector<TrainingExample> local;
  for (int f = rank; f < n_frames; f += size) {
    auto neg = mineHardNegatives(model, training_, f, *extractor_, ho);
    for (auto& e : neg) local.push_back(std::move(e));
    if (progress && rank == 0) {
      TrainingProgress p;
      p.epoch = epoch_;
      p.epochs = options_.epochs;
      p.batch = static_cast<std::size_t>(f + 1);
      p.batches = static_cast<std::size_t>(n_frames);
      p.phase = "mining";
      progress(p);
    }
  }
  n_local = static_cast<std::uint32_t>(local.size());
  w.put<std::uint32_t>(n_local);
  for (const auto& e : local) putExample(w, e, true);
  std::vector<TrainingExample> all;
  const auto blobs = comm_->allGather(w.bytes());
  for (const auto& blob : blobs) {
    ByteReader<TrainingDataError> r(blob, 0, "gathered negatives");
    const auto n = r.get<std::uint32_t>();
    for (std::uint32_t i = 0; i < n; ++i) all.push_back(getExample(r, true));
  }
  // Same order whatever the number of processes: by frame, then as mined (highest score first).
  std::stable_sort(all.begin(), all.end(), [](const TrainingExample& a, const TrainingExample& b) {
    return a.frame < b.frame;
  });
  rec.mined_added += all.size();
  for (auto& e : all) examples_.push_back(std::move(e));
  rec.hnm_seconds += secondsSince(t0);
}

void Trainer::validate(const ProgressCallback& progress, EpochRecord& rec) {
  if (comm_->rank() != 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  if (progress) {
    TrainingProgress p;
    p.epoch = epoch_;
    p.epochs = options_.epochs;
    p.phase = "validation";
    progress(p);
  }
  const Model model = currentModel();
  ValidationOptions vo = options_.validation;
  vo.threads = options_.threads;
  for (const TrainingSet& s : validation_) rec.validation.push_back(validateModel(model, s, vo));
  rec.validation_seconds = secondsSince(t0);
  const double ap = rec.validation.front().ap_image;
  if (ap > best_ap_) {
    best_ap_ = ap;
    best_epoch_ = epoch_;
    const Model m = currentModel();
    saveModel((fs::path(run_dir_) / kBestModelFile).string(), *m.network, m.metadata);
  }
}

double Trainer::benchmarkForwardBackward(std::size_t count) {
  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  count = std::min(count, examples_.size());
  std::vector<NetworkGradients> grads(static_cast<std::size_t>(threads), NetworkGradients(*net_));
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < static_cast<long>(count); ++i) {
    const TrainingExample& ex = examples_[static_cast<std::size_t>(i)];
    CellCoord centre;
    const SparseFeatureGrid grid = extractor_->features(ex, mixSeed(1, 2, i), centre);
    NetworkCache cache;
    const std::vector<float> s = net_->forwardTrainAt(grid, {centre}, cache);
    std::vector<float> g(1);
    hingeLoss(s[0], ex.label, &g[0]);
    NetworkGradients& gr = grads[static_cast<std::size_t>(omp_get_thread_num())];
    net_->backwardAt(cache, g, gr, options_.l1_lambda);
  }
  return static_cast<double>(count) / std::max(1e-9, secondsSince(t0));
}

double Trainer::benchmarkMining(int frames) {
  const auto t0 = std::chrono::steady_clock::now();
  const Model model = currentModel();
  HardNegativeOptions ho = options_.hnm;
  ho.threads = options_.threads;
  const int n = std::min(frames, static_cast<int>(training_.frames().size()));
  for (int f = 0; f < n; ++f) mineHardNegatives(model, training_, f, *extractor_, ho);
  return secondsSince(t0);
}

}  // namespace pcl_vote3deep
