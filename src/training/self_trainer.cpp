// SelfTrainer: rounds of pseudo-labelling, fine-tuning and measuring (see self_trainer.h).
#include "pcl_vote3deep/training/self_trainer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/kitti/kitti_benchmark.h"
#include "pcl_vote3deep/training/detection_validation.h"
#include "run_folder.h"
#include "trainer_json.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;
using nlohmann::json;

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PseudoLabelCounts, scans, labelled_frames, views, positives,
                                   ignored, in_labelled_view)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SelfTrainingFigures, set, n_gt, n_detections, ap_2d, ap_2d_low,
                                   ap_2d_high, ap_bev, ap_bev_low, ap_bev_high, ap_3d)
// Records of runs written before `sources` existed read as without it.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SelfTrainingRound, round, model, pseudo_labels,
                                                training_run, counts, sources, validation, kept,
                                                seconds)

namespace {

constexpr const char* kSelfTrainingFile = "selftrain.json";
constexpr const char* kRoundFile = "round.json";
constexpr const char* kPseudoFile = "pseudo.json";  ///< written when a round's labels are done
constexpr const char* kRoundModelFile = "model.v3dmodel";

/// A path as the report writes it: relative to the current directory (the repository root for
/// the project's own commands), so that reports name no machine's absolute paths.
std::string reportPath(const std::string& p) {
  std::error_code ec;
  const fs::path rel = fs::proximate(fs::absolute(p, ec), fs::current_path(ec), ec);
  return ec ? p : rel.lexically_normal().string();
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrainingDataError(path + ": cannot read");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

json parseJsonFile(const std::string& path) {
  try {
    return json::parse(readText(path));
  } catch (const json::exception& e) {
    throw TrainingDataError(path + ": not valid JSON: " + e.what());
  }
}

KittiClass kittiClassOf(const std::string& name) {
  for (const KittiClass c : kKittiClasses)
    if (kittiClassName(c) == name) return c;
  throw std::invalid_argument("SelfTrainer: class '" + name +
                              "' has no KITTI metric (Car, Pedestrian, Cyclist)");
}

bool sameFileContents(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::file_size(a, ec) != fs::file_size(b, ec) || ec) return false;
  return readText(a) == readText(b);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json optionsJson(const SelfTrainingOptions& o) {
  return json{{"fine_tune", o.fine_tune},
              {"unlabelled", o.unlabelled},
              {"unlabelled_weight", o.unlabelled_weight},
              {"rounds", o.rounds},
              {"positive_threshold", o.pseudo.positive_threshold},
              {"ignore_threshold", o.pseudo.ignore_threshold},
              {"threads", o.pseudo.threads},
              {"bootstrap_resamples", o.bootstrap_resamples},
              {"confidence", o.confidence}};
}

SelfTrainingOptions optionsFromJson(const json& j) {
  SelfTrainingOptions o;
  o.fine_tune = j.at("fine_tune").get<TrainerOptions>();
  o.unlabelled = j.at("unlabelled").get<std::vector<std::string>>();
  o.unlabelled_weight = j.at("unlabelled_weight");
  o.rounds = j.at("rounds");
  o.pseudo.positive_threshold = j.at("positive_threshold");
  o.pseudo.ignore_threshold = j.at("ignore_threshold");
  o.pseudo.threads = j.at("threads");
  o.bootstrap_resamples = j.at("bootstrap_resamples");
  o.confidence = j.at("confidence");
  return o;
}

void checkOptions(const SelfTrainingOptions& o) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("SelfTrainer: " + m); };
  if (o.rounds < 1) bad("rounds must be >= 1");
  if (o.unlabelled.empty()) bad("no unlabelled data folder given");
  if (!(o.unlabelled_weight > 0.0) || !std::isfinite(o.unlabelled_weight))
    bad("the unlabelled frames' weight must be a positive number");
  if (!std::isfinite(o.pseudo.positive_threshold) || !std::isfinite(o.pseudo.ignore_threshold))
    bad("pseudo-label thresholds must be finite");
  if (o.pseudo.ignore_threshold > o.pseudo.positive_threshold)
    bad("the ignore threshold must not exceed the pseudo-label threshold");
  if (o.bootstrap_resamples < 1) bad("bootstrap resamples must be >= 1");
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) bad("confidence must be in (0, 1)");
  if (o.fine_tune.init_model.empty()) bad("self-training starts from a trained model (init_model)");
}

/// The round model: the fine-tuned network with the start model's operating settings (the
/// orientations it runs at, threshold, NMS, refinement), which the trainer does not carry: the
/// next round's pseudo-labels and every measurement run it as the start model ran.
Model operatingModel(const Model& trained, const Model& start, int round) {
  Model m = trained;
  m.metadata.orientation_bins = start.metadata.orientation_bins;
  m.metadata.orientation_span = start.metadata.orientation_span;
  m.metadata.score_threshold = start.metadata.score_threshold;
  m.metadata.nms_overlap = start.metadata.nms_overlap;
  m.metadata.refinement = start.metadata.refinement;
  json p{{"self_training_round", round},
         {"operating_settings", "the start model's (orientations, threshold, NMS, refinement)"}};
  try {
    p["training"] = json::parse(trained.metadata.provenance);
  } catch (const json::exception&) {
    p["training"] = trained.metadata.provenance;
  }
  m.metadata.provenance = p.dump();
  return m;
}

std::string figureText(double ap, double lo, double hi) {
  char b[64];
  std::snprintf(b, sizeof(b), "%.1f [%.1f, %.1f]", ap, lo, hi);
  return b;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

SelfTrainer::SelfTrainer(const SelfTrainingOptions& options, std::vector<DataFolder> labelled,
                         std::vector<std::string> validation, const std::string& run_dir)
    : options_(options),
      labelled_(std::move(labelled)),
      validation_folders_(std::move(validation)),
      run_dir_(run_dir) {
  checkOptions(options_);
  if (validation_folders_.empty()) throw TrainingDataError("self-training: no validation folder");
  const Model start = loadModel(options_.fine_tune.init_model);  // ModelFileError names it
  if (start.metadata.class_name != options_.fine_tune.class_name)
    throw std::invalid_argument("SelfTrainer: start model " + options_.fine_tune.init_model +
                                " detects " + start.metadata.class_name + ", not " +
                                options_.fine_tune.class_name);
  load();
  fs::create_directories(run_dir_);
  const fs::path copy = fs::path(run_dir_) / kInitModelFile;
  if (!(fs::exists(copy) && fs::equivalent(options_.fine_tune.init_model, copy)))
    fs::copy_file(options_.fine_tune.init_model, copy, fs::copy_options::overwrite_existing);
  // Rounds of an earlier run in this folder belong to other options.
  for (int r = 0; fs::exists(roundDir(r)); ++r) fs::remove_all(roundDir(r));
  const json j{{"options", optionsJson(options_)},
               {"training", labelled_},
               {"validation", validation_folders_}};
  writeWholeFileAtomic((fs::path(run_dir_) / kSelfTrainingFile).string(), j.dump(2));
}

bool SelfTrainer::isRunFolder(const std::string& run_dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(run_dir) / kSelfTrainingFile, ec);
}

std::unique_ptr<SelfTrainer> SelfTrainer::resume(const std::string& run_dir) {
  const std::string path = (fs::path(run_dir) / kSelfTrainingFile).string();
  if (!isRunFolder(run_dir)) throw TrainingDataError(path + ": no self-training run to resume");
  const json j = parseJsonFile(path);
  std::unique_ptr<SelfTrainer> t(new SelfTrainer());
  t->run_dir_ = run_dir;
  try {
    t->options_ = optionsFromJson(j.at("options"));
    t->labelled_ = j.at("training").get<std::vector<DataFolder>>();
    t->validation_folders_ = j.at("validation").get<std::vector<std::string>>();
  } catch (const json::exception& e) {
    throw TrainingDataError(path + ": " + e.what());
  }
  // The run's own copy of the start model: the source file may have moved.
  t->options_.fine_tune.init_model = (fs::path(run_dir) / kInitModelFile).string();
  checkOptions(t->options_);
  t->load();
  return t;
}

void SelfTrainer::load() {
  const std::string& cls = options_.fine_tune.class_name;
  kittiClassOf(cls);  // throws for a class without a metric
  const TrainingSet training = TrainingSet::load(labelled_, cls, std::nullopt, "training");
  reference_ = training.frames().front().calibration;
  validation_.clear();
  for (const std::string& v : validation_folders_) {
    validation_.push_back(TrainingSet::load({DataFolder{v, 1.0}}, cls, {}, "validation"));
    if (validation_.back().objectCount() == 0)
      throw TrainingDataError(v + ": validation set has no " + cls + " labels");
  }
  // Every scan is read once now: a bad one stops the run before any work, not in round 3.
  scans_.clear();
  for (const std::string& dir : options_.unlabelled) {
    scans_.push_back(listUnlabelledScans(dir));
    for (const UnlabelledScan& s : scans_.back()) {
      pcl::PointCloud<pcl::PointXYZI> cloud;
      loadTrainingCloud(s.cloud_path, cloud);
      for (const TrainingSet& v : validation_)
        for (const TrainingFrame& f : v.frames())
          if (sameFileContents(s.cloud_path, f.cloud_path))
            throw TrainingDataError(s.cloud_path + ": the same cloud as validation frame " +
                                    f.cloud_path + ": validation frames are never pseudo-labelled");
    }
  }
}

std::string SelfTrainer::roundDir(int round) const {
  char b[32];
  std::snprintf(b, sizeof(b), "round_%02d", round);
  return (fs::path(run_dir_) / b).string();
}

std::string SelfTrainer::bestModel() const {
  return (fs::path(run_dir_) / kBestModelFile).string();
}

void SelfTrainer::measure(const Model& model, SelfTrainingRound& record,
                          const ProgressCallback& progress) {
  if (progress) {
    SelfTrainingProgress p;
    p.phase = "evaluation";
    p.round = record.round;
    p.rounds = options_.rounds;
    progress(p);
  }
  const KittiClass cls = kittiClassOf(model.metadata.class_name);
  ValidationOptions vo;
  vo.score_threshold = -1.0f;  // every detection above -1, as the project's AP figures
  vo.threads = options_.pseudo.threads;
  KittiEvaluator::Options eo;
  eo.orientation = false;
  const KittiEvaluator evaluator(eo);
  const KittiBootstrapOptions bo{options_.bootstrap_resamples, options_.confidence, 1};
  record.validation.clear();
  for (std::size_t i = 0; i < validation_.size(); ++i) {
    std::vector<FrameLabels> gt, results;
    detectValidationFrames(model, validation_[i], vo, gt, results);
    const KittiEvaluationResult r = evaluator.evaluate(gt, results);
    const KittiApResult& img = r.get(KittiMetric::kImage, cls, KittiDifficulty::kModerate);
    const KittiApResult& bev = r.get(KittiMetric::kBev, cls, KittiDifficulty::kModerate);
    const KittiApBootstrap bi =
        evaluator.bootstrap(gt, results, KittiMetric::kImage, cls, KittiDifficulty::kModerate, bo);
    const KittiApBootstrap bb =
        evaluator.bootstrap(gt, results, KittiMetric::kBev, cls, KittiDifficulty::kModerate, bo);
    SelfTrainingFigures f;
    f.set = reportPath(validation_folders_[i]);
    f.n_gt = img.n_gt;
    f.n_detections = img.n_detections;
    f.ap_2d = img.ap_11_recall;
    f.ap_2d_low = bi.ap_11_recall.lower;
    f.ap_2d_high = bi.ap_11_recall.upper;
    f.ap_bev = bev.ap_11_recall;
    f.ap_bev_low = bb.ap_11_recall.lower;
    f.ap_bev_high = bb.ap_11_recall.upper;
    f.ap_3d = r.get(KittiMetric::k3d, cls, KittiDifficulty::kModerate).ap_11_recall;
    record.validation.push_back(f);
  }
}

int SelfTrainer::run(const ProgressCallback& progress) {
  const Model start = loadModel((fs::path(run_dir_) / kInitModelFile).string());
  auto announce = [&](const SelfTrainingRound& rec, bool resumed) {
    if (!progress) return;
    SelfTrainingProgress p;
    p.phase = "round";
    p.round = rec.round;
    p.rounds = options_.rounds;
    p.record = &rec;
    p.resumed = resumed;
    progress(p);
  };
  int done = 0;
  rounds_.clear();
  stop_reason_.clear();
  for (int r = 0; r <= options_.rounds; ++r) {
    const fs::path dir = roundDir(r);
    const fs::path record_file = dir / kRoundFile;
    if (fs::is_regular_file(record_file)) {  // finished in an earlier session
      rounds_.push_back(parseJsonFile(record_file.string()).get<SelfTrainingRound>());
      announce(rounds_.back(), true);
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      SelfTrainingRound rec;
      rec.round = r;
      fs::create_directories(dir);
      Model model;
      if (r == 0) {
        model = start;
        rec.model = reportPath((fs::path(run_dir_) / kInitModelFile).string());
      } else {
        // The model the round starts from: the last kept round's.
        std::string current = (fs::path(run_dir_) / kInitModelFile).string();
        for (const SelfTrainingRound& k : rounds_)
          if (k.kept && k.round > 0)
            current = (fs::path(roundDir(k.round)) / kRoundModelFile).string();
        const Model current_model = loadModel(current);
        // 1. Pseudo-labels (redone unless finished: pseudo.json is written last).
        const fs::path pseudo = dir / "pseudo";
        const fs::path pseudo_file = dir / kPseudoFile;
        if (fs::is_regular_file(pseudo_file)) {
          const json j = parseJsonFile(pseudo_file.string());
          rec.counts = j.at("counts").get<PseudoLabelCounts>();
          rec.sources = j.at("sources").get<std::vector<PseudoLabelCounts>>();
        } else {
          fs::remove_all(pseudo);
          std::size_t total = 0, n = 0;
          for (const auto& s : scans_) total += s.size();
          rec.sources.assign(scans_.size(), PseudoLabelCounts());
          for (std::size_t si = 0; si < scans_.size(); ++si)
            for (const UnlabelledScan& scan : scans_[si]) {
              rec.sources[si] += writePseudoLabelledViews(current_model, scan, reference_,
                                                          "u" + std::to_string(si) + "_",
                                                          pseudo.string(), options_.pseudo);
              if (progress) {
                SelfTrainingProgress p;
                p.phase = "pseudo-labels";
                p.round = r;
                p.rounds = options_.rounds;
                p.done = ++n;
                p.total = total;
                progress(p);
              }
            }
          for (const PseudoLabelCounts& c : rec.sources) rec.counts += c;
          writeWholeFileAtomic(pseudo_file.string(),
                               json{{"counts", rec.counts}, {"sources", rec.sources}}.dump(2));
        }
        rec.pseudo_labels = reportPath(pseudo.string());
        // 2. Fine-tuning on the labelled folders and the pseudo-labelled frames.
        const fs::path train_dir = dir / "train";
        rec.training_run = reportPath(train_dir.string());
        std::unique_ptr<Trainer> trainer;
        if (fs::is_regular_file(train_dir / kCheckpointFile)) {
          trainer = Trainer::resume(train_dir.string(), nullptr);
        } else {
          TrainerOptions o = options_.fine_tune;
          o.init_model = current;
          if (!o.command_line.empty())
            o.command_line += " (self-training round " + std::to_string(r) + ")";
          std::vector<DataFolder> folders = labelled_;
          folders.push_back(DataFolder{pseudo.string(), options_.unlabelled_weight});
          TrainingSet training = TrainingSet::load(folders, o.class_name, std::nullopt, "training");
          trainer =
              std::make_unique<Trainer>(o, std::move(training), validation_, train_dir.string());
        }
        trainer->train([&](const TrainingProgress& tp) {
          if (!progress) return;
          SelfTrainingProgress p;
          p.phase = "training";
          p.round = r;
          p.rounds = options_.rounds;
          p.training = &tp;
          progress(p);
        });
        const Model trained = loadModel((train_dir / kBestModelFile).string());
        model = operatingModel(trained, start, r);
        const fs::path model_file = dir / kRoundModelFile;
        saveModel(model_file.string(), *model.network, model.metadata);
        rec.model = reportPath(model_file.string());
      }
      // 3. Measurement; 4. kept if the first validation set's 2D AP rose.
      measure(model, rec, progress);
      double best = -1.0;
      for (const SelfTrainingRound& k : rounds_)
        if (k.kept) best = k.validation.front().ap_2d;
      rec.kept = r == 0 || rec.validation.front().ap_2d > best;
      rec.seconds = secondsSince(t0);
      if (rec.kept) {  // written whole, then renamed: never half a model under that name
        saveModel(bestModel() + ".partial", *model.network, model.metadata);
        fs::rename(bestModel() + ".partial", bestModel());
      }
      writeWholeFileAtomic(record_file.string(), json(rec).dump(2));
      rounds_.push_back(rec);
      if (r > 0) ++done;
      writeReports();
      announce(rounds_.back(), false);
    }
    const SelfTrainingRound& last = rounds_.back();
    if (!last.kept) {
      double best = 0.0;
      for (const SelfTrainingRound& k : rounds_)
        if (k.kept) best = k.validation.front().ap_2d;
      char b[256];
      std::snprintf(b, sizeof(b),
                    "round %d did not raise the validation figure (moderate 2D AP %.1f, best "
                    "%.1f): stopped",
                    last.round, last.validation.front().ap_2d, best);
      stop_reason_ = b;
      break;
    }
  }
  if (stop_reason_.empty()) stop_reason_ = "all " + std::to_string(options_.rounds) + " rounds ran";
  writeReports();
  return done;
}

void SelfTrainer::writeReports() const {
  json j{{"class", options_.fine_tune.class_name},
         {"start_model", reportPath((fs::path(run_dir_) / kInitModelFile).string())},
         {"best_model", reportPath(bestModel())},
         {"unlabelled", json::array()},
         {"positive_threshold", options_.pseudo.positive_threshold},
         {"ignore_threshold", options_.pseudo.ignore_threshold},
         {"figure", "moderate AP_11 at actual recall levels, every detection above -1, " +
                        std::to_string(static_cast<int>(std::lround(100 * options_.confidence))) +
                        " % bootstrap interval over frames"},
         {"rounds", rounds_},
         {"finished", !stop_reason_.empty()},
         {"stop_reason", stop_reason_}};
  for (const std::string& u : options_.unlabelled) j["unlabelled"].push_back(reportPath(u));
  writeWholeFileAtomic((fs::path(run_dir_) / "report.json").string(), j.dump(2));

  std::ostringstream md;
  md << "# Self-training: " << options_.fine_tune.class_name << "\n\n"
     << "Start model `" << reportPath((fs::path(run_dir_) / kInitModelFile).string())
     << "`; pseudo-labels at score >= " << options_.pseudo.positive_threshold
     << ", ignored (DontCare) in [" << options_.pseudo.ignore_threshold << ", "
     << options_.pseudo.positive_threshold << "). Moderate AP_11 at actual recall levels, every "
     << "detection above -1, " << std::lround(100 * options_.confidence)
     << " % bootstrap interval over frames. A round is kept if the first set's 2D AP rose.\n\n"
     << "| round | model | scans | views | pseudo-labels (per folder) | ignored |";
  for (const std::string& v : validation_folders_)
    md << " `" << reportPath(v) << "` 2D | BEV | 3D |";
  md << " kept |\n|---|---|---:|---:|---:|---:|";
  for (std::size_t i = 0; i < validation_folders_.size(); ++i) md << "---|---|---:|";
  md << "---|\n";
  for (const SelfTrainingRound& r : rounds_) {
    md << "| " << r.round << " | `" << r.model << "` | " << r.counts.scans << " | "
       << r.counts.views << " | " << r.counts.positives;
    for (std::size_t i = 0; i < r.sources.size() && r.sources.size() > 1; ++i)
      md << (i ? " + " : " (") << r.sources[i].positives << (i + 1 == r.sources.size() ? ")" : "");
    md << " | " << r.counts.ignored << " |";
    for (const SelfTrainingFigures& f : r.validation) {
      char b[32];
      std::snprintf(b, sizeof(b), "%.1f", f.ap_3d);
      md << " " << figureText(f.ap_2d, f.ap_2d_low, f.ap_2d_high) << " | "
         << figureText(f.ap_bev, f.ap_bev_low, f.ap_bev_high) << " | " << b << " |";
    }
    md << " " << (r.round == 0 ? "start" : r.kept ? "yes" : "no") << " |\n";
  }
  if (!stop_reason_.empty())
    md << "\n" << stop_reason_ << "; best model `" << reportPath(bestModel()) << "`.\n";
  writeWholeFileAtomic((fs::path(run_dir_) / "report.md").string(), md.str());
}

}  // namespace pcl_vote3deep
