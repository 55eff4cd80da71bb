// The trainer end to end on a few simulated frames (made by the training_sim_frames fixture):
// the loss falls and validation AP is above chance; an interrupted and resumed run gives the
// uninterrupted run's model byte for byte; the thread count does not change the model; bad data
// is reported before training.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "common/dirs_test_support.h"
#include "pcl_vote3deep/training/source_version.h"
#include "pcl_vote3deep/training/trainer.h"

using namespace pcl_vote3deep;
namespace fs = std::filesystem;

namespace {

const std::string kSim = TRAINING_SIM_DIR;

TrainingSet trainSet() {
  return TrainingSet::load({DataFolder{kSim + "/train"}}, "Car", {}, "training");
}
std::vector<TrainingSet> valSets() {
  return {TrainingSet::load({DataFolder{kSim + "/val"}}, "Car", {}, "validation")};
}

TrainerOptions tinyOptions() {
  TrainerOptions o;
  o.model = 'B';
  o.hidden_filters = 4;
  o.epochs = 4;
  o.hnm_every = 2;
  o.hnm.per_frame = 5;
  o.hnm.score_threshold = 0.0f;
  o.val_every = 2;
  o.validation.score_threshold = 0.0f;
  o.seed = 7;
  o.threads = 2;
  o.command_line = "vote3deep_train --test 'tiny options'";
  return o;
}

std::vector<char> bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(Trainer, TinyModelLearnsOnSimulatedFrames) {
  const fs::path dir = test::freshTestDir("trainer_tiny");
  TrainerOptions o = tinyOptions();
  o.epochs = 12;
  o.hnm_every = 6;
  o.val_every = 6;
  o.sgd.learning_rate =
      1e-2f;  // few examples: a larger step than the paper's to learn in 12 epochs
  Trainer t(o, trainSet(), valSets(), dir.string());
  EXPECT_GT(t.numPositives(), 20u);
  // Chance: the untrained (He-initialised) network as the detector on the same frames.
  Model untrained;
  untrained.metadata = t.metadata();
  untrained.network = std::make_shared<Network>(t.network());
  const ValidationResult chance = validateModel(untrained, valSets()[0], o.validation);
  const ObjectBox b = t.metadata().box;
  EXPECT_GT(b.length, 3.0f);
  EXPECT_LT(b.length, 6.0f);
  t.train();
  ASSERT_EQ(t.history().size(), 12u);
  const auto& h = t.history();
  // Before the first mining round the example set is fixed: the loss must fall.
  EXPECT_LT(h[5].loss, 0.6 * h[0].loss);
  EXPECT_LT(h[11].loss, h[6].loss);  // and again after the hard negatives joined
  EXPECT_GT(h[6].mined, 0u);
  ASSERT_EQ(h[11].validation.size(), 1u);
  const ValidationResult& v = h[11].validation[0];
  EXPECT_TRUE(v.valid);
  // The tiny validation set holds few cars, so the benchmark's sampling quantises its AP to
  // steps of 1/11 (KittiApResult::ap_11_recall); judge learning by AP at actual recall levels.
  EXPECT_GT(v.ap_image_recall, chance.ap_image_recall + 3.0)
      << "untrained " << chance.ap_image_recall << ", n_gt " << v.n_gt;
  EXPECT_GT(v.ap_image, chance.ap_image) << "untrained " << chance.ap_image;
  std::printf(
      "tiny model (%d cars), moderate AP 2D %.1f (at recall levels %.1f, loose %.1f), BEV %.1f, "
      "3D %.1f (loose %.1f); untrained 2D %.1f (%.1f, loose %.1f); loss %.3f -> %.3f\n",
      v.n_gt, v.ap_image, v.ap_image_recall, v.ap_image_loose, v.ap_bev, v.ap_3d, v.ap_3d_loose,
      chance.ap_image, chance.ap_image_recall, chance.ap_image_loose, h[0].loss, h[5].loss);
  for (const char* f : {"best.v3dmodel", "last.v3dmodel", "checkpoint.bin", "log.csv", "loss.png",
                        "ap.png", "run.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const Model m = loadModel((dir / "last.v3dmodel").string());
  EXPECT_EQ(m.metadata.box.length, b.length);
  // Provenance names the command and the code (git describe at build time) that made it.
  const auto prov = nlohmann::json::parse(m.metadata.provenance);
  EXPECT_EQ(prov.at("trainer"), "vote3deep_train");
  EXPECT_EQ(prov.at("command"), "vote3deep_train --test 'tiny options'");
  EXPECT_EQ(prov.at("source_version"), std::string(sourceVersion()));
  EXPECT_FALSE(std::string(sourceVersion()).empty());
  EXPECT_EQ(prov.at("library_version"), std::string(libraryVersion()));
  EXPECT_EQ(prov.at("options").at("seed"), 7);
  EXPECT_EQ(prov.at("options").count("command_line"), 0u);  // once, at the top level
}

TEST(Trainer, ResumeGivesTheUninterruptedModel) {
  const fs::path a = test::freshTestDir("trainer_uninterrupted");
  const fs::path b = test::freshTestDir("trainer_interrupted");
  {
    Trainer t(tinyOptions(), trainSet(), valSets(), a.string());
    t.train();
  }
  {
    Trainer t(tinyOptions(), trainSet(), valSets(), b.string());
    EXPECT_EQ(t.train(nullptr, 3), 3);  // "killed" after epoch 3 (after a mining round)
  }
  auto r = Trainer::resume(b.string(), nullptr);
  EXPECT_EQ(r->epochsDone(), 3);
  EXPECT_EQ(r->train(), 1);
  EXPECT_EQ(bytes(a / "last.v3dmodel"), bytes(b / "last.v3dmodel"));
  EXPECT_EQ(bytes(a / "best.v3dmodel"), bytes(b / "best.v3dmodel"));
  // The checkpoints hold timings, the rest of the state must agree.
  ASSERT_EQ(r->history().size(), 4u);
  const auto ha = Trainer::resume(a.string(), nullptr);
  for (std::size_t e = 0; e < 4; ++e) {
    EXPECT_EQ(ha->history()[e].loss, r->history()[e].loss) << e;
    EXPECT_EQ(ha->history()[e].mined, r->history()[e].mined) << e;
  }
  EXPECT_EQ(ha->numExamples(), r->numExamples());
}

TEST(Trainer, ExtendedRunIsTheLongerRun) {
  // A 4-epoch run ends on a mining epoch (hnm_every 2) and so skips that round; extended to 6
  // epochs it must still be the run started with 6.
  const fs::path a = test::freshTestDir("trainer_six_epochs");
  const fs::path b = test::freshTestDir("trainer_four_then_six");
  TrainerOptions six = tinyOptions();
  six.epochs = 6;
  Trainer ta(six, trainSet(), valSets(), a.string());
  ta.train();
  {
    Trainer t(tinyOptions(), trainSet(), valSets(), b.string());
    EXPECT_EQ(t.train(), 4);
  }
  auto r = Trainer::resume(b.string(), nullptr);
  EXPECT_THROW(r->extendTo(3, ""), std::invalid_argument);
  r->extendTo(6, "(extended)");
  EXPECT_EQ(r->train(), 2);
  EXPECT_EQ(ta.network().flatParameters(), r->network().flatParameters());
  ASSERT_EQ(r->history().size(), 6u);
  for (std::size_t e = 0; e < 6; ++e) {
    EXPECT_EQ(ta.history()[e].loss, r->history()[e].loss) << e;
    EXPECT_EQ(ta.history()[e].mined_added, r->history()[e].mined_added) << e;
  }
  EXPECT_GT(r->history()[3].mined_added, 0u);  // the round the 4-epoch run skipped
  EXPECT_EQ(ta.numExamples(), r->numExamples());
  const auto prov =
      nlohmann::json::parse(loadModel((b / "last.v3dmodel").string()).metadata.provenance);
  EXPECT_EQ(prov.at("options").at("epochs"), 6);
  EXPECT_EQ(prov.at("command"), "vote3deep_train --test 'tiny options' (extended)");
  // And the extension survives a further resume.
  EXPECT_EQ(Trainer::resume(b.string(), nullptr)->options().epochs, 6);
}

TEST(Trainer, FineTuningStartsFromTheInitModelAndResumesFromItsCopy) {
  const fs::path base = test::freshTestDir("trainer_init_base");
  TrainerOptions o = tinyOptions();
  o.epochs = 2;
  Trainer(o, trainSet(), valSets(), base.string()).train();
  const fs::path init = base / "init_source.v3dmodel";
  fs::copy_file(base / "last.v3dmodel", init);
  const Model m = loadModel(init.string());

  TrainerOptions ft = tinyOptions();
  ft.init_model = init.string();
  ft.seed = 8;
  ft.epochs = 3;
  const fs::path a = test::freshTestDir("trainer_init_whole");
  Trainer ta(ft, trainSet(), valSets(), a.string());
  // The init model's weights and boxes, not He initialisation or the labels' percentiles.
  EXPECT_EQ(ta.network().flatParameters(), m.network->flatParameters());
  EXPECT_EQ(ta.metadata().box.length, m.metadata.box.length);
  EXPECT_EQ(ta.metadata().output_box.width, m.metadata.output_box.width);
  EXPECT_TRUE(fs::exists(a / "init.v3dmodel"));
  ta.train();
  ASSERT_EQ(ta.history().size(), 3u);
  EXPECT_GT(ta.history()[0].mined_added, 0u);  // mined before the first epoch
  EXPECT_GT(ta.history()[0].mined, 0u);        // and trained on in it
  EXPECT_NE(ta.network().flatParameters(), m.network->flatParameters());
  const auto prov =
      nlohmann::json::parse(loadModel((a / "last.v3dmodel").string()).metadata.provenance);
  EXPECT_EQ(prov.at("init_model_provenance"), m.metadata.provenance);
  EXPECT_EQ(prov.at("options").at("init_model"), init.string());

  // Interrupted after epoch 1, the source model deleted: resume reads the run folder's copy.
  const fs::path b = test::freshTestDir("trainer_init_interrupted");
  EXPECT_EQ(Trainer(ft, trainSet(), valSets(), b.string()).train(nullptr, 1), 1);
  fs::remove(init);
  auto r = Trainer::resume(b.string(), nullptr);
  EXPECT_EQ(r->train(), 2);
  EXPECT_EQ(bytes(a / "last.v3dmodel"), bytes(b / "last.v3dmodel"));

  // A model of another class, cell size or architecture is refused before training.
  fs::copy_file(base / "last.v3dmodel", init);
  TrainerOptions bad = ft;
  bad.hidden_filters = 8;
  EXPECT_THROW(Trainer(bad, trainSet(), valSets(), b.string()), std::invalid_argument);
  bad = ft;
  bad.class_name = "Pedestrian";
  EXPECT_THROW(Trainer(bad, trainSet(), valSets(), b.string()), std::invalid_argument);
  bad = ft;
  bad.cell_size = 0.25f;
  EXPECT_THROW(Trainer(bad, trainSet(), valSets(), b.string()), std::invalid_argument);
  bad = ft;
  bad.init_model = (b / "missing.v3dmodel").string();
  EXPECT_THROW(Trainer(bad, trainSet(), valSets(), b.string()), ModelFileError);
}

TEST(Trainer, FineTuningCanReportTheTrainingLabelsBox) {
  // An init model whose reported box is not its training labels' median (as a model trained on
  // labels of another convention): with output_box_from_labels the run reports the labels'
  // output_percentile box, and keeps the init model's fixed box (its network's receptive field).
  const fs::path base = test::freshTestDir("trainer_label_box_base");
  TrainerOptions o = tinyOptions();
  o.epochs = 1;
  Trainer tb(o, trainSet(), valSets(), base.string());
  const ObjectBox labels_median = tb.metadata().output_box;
  tb.train();
  Model m = loadModel((base / "last.v3dmodel").string());
  m.metadata.output_box = ObjectBox{1.0f, 0.5f, 2.5f};
  const fs::path init = base / "other_box.v3dmodel";
  saveModel(init.string(), *m.network, m.metadata);

  TrainerOptions ft = tinyOptions();
  ft.init_model = init.string();
  ft.epochs = 1;
  const fs::path a = test::freshTestDir("trainer_label_box_kept");
  EXPECT_FLOAT_EQ(Trainer(ft, trainSet(), valSets(), a.string()).metadata().output_box.length,
                  1.0f);
  ft.output_box_from_labels = true;
  const fs::path b = test::freshTestDir("trainer_label_box_labels");
  Trainer t(ft, trainSet(), valSets(), b.string());
  EXPECT_FLOAT_EQ(t.metadata().output_box.length, labels_median.length);
  EXPECT_FLOAT_EQ(t.metadata().output_box.width, labels_median.width);
  EXPECT_FLOAT_EQ(t.metadata().output_box.height, labels_median.height);
  EXPECT_EQ(t.metadata().box.length, m.metadata.box.length);
  EXPECT_EQ(t.network().flatParameters(), m.network->flatParameters());
  t.train();
  // resume() reads the option back from run.json.
  auto r = Trainer::resume(b.string(), nullptr);
  EXPECT_TRUE(r->options().output_box_from_labels);
  EXPECT_FLOAT_EQ(r->metadata().output_box.length, labels_median.length);
}

TEST(Trainer, ThreadCountDoesNotChangeTheModel) {
  const fs::path a = test::freshTestDir("trainer_threads1");
  const fs::path b = test::freshTestDir("trainer_threads2");
  TrainerOptions o = tinyOptions();
  o.epochs = 3;
  o.threads = 1;
  Trainer(o, trainSet(), valSets(), a.string()).train();
  o.threads = 2;
  Trainer(o, trainSet(), valSets(), b.string()).train();
  EXPECT_EQ(bytes(a / "last.v3dmodel"), bytes(b / "last.v3dmodel"));
}

TEST(Trainer, BadDataIsReportedBeforeTraining) {
  const fs::path dir = test::freshTestDir("trainer_bad_data");
  // A copy of one simulated frame whose Car label is moved 500 m away.
  const fs::path d = dir / "data";
  for (const char* sub : {"velodyne", "label_2", "calib"}) fs::create_directories(d / sub);
  fs::copy_file(kSim + "/train/velodyne/000000.bin", d / "velodyne/000000.bin");
  fs::copy_file(kSim + "/train/calib/000000.txt", d / "calib/000000.txt");
  {
    std::ofstream l(d / "label_2/000000.txt");
    l << "Car 0.00 0 0.0 100 100 200 200 1.5 1.8 4.2 2.0 1.6 500.0 0.0\n";
  }
  const fs::path run = dir / "run";
  try {
    Trainer t(tinyOptions(), TrainingSet::load({DataFolder{d.string()}}, "Car", {}, "training"),
              valSets(), run.string());
    FAIL() << "expected TrainingDataError";
  } catch (const TrainingDataError& e) {
    EXPECT_NE(std::string(e.what()).find("000000.txt:1: Car label"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the point cloud"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(run / "checkpoint.bin"));
  // Missing calibration.
  fs::remove(d / "calib/000000.txt");
  EXPECT_THROW(TrainingSet::load({DataFolder{d.string()}}, "Car", {}, "training"),
               TrainingDataError);
  // A validation set without the class.
  EXPECT_THROW(Trainer(tinyOptions(), trainSet(),
                       {TrainingSet::load({DataFolder{kSim + "/val"}}, "Tram", {}, "validation")},
                       run.string()),
               TrainingDataError);
  // An id list naming an unknown frame.
  EXPECT_THROW(TrainingSet::load({DataFolder{kSim + "/train"}}, "Car",
                                 std::vector<std::string>{"999999"}, "training"),
               TrainingDataError);
}

TEST(Trainer, PositiveFractionDrawsPositivesToTheirShare) {
  // Mining adds negatives after epoch 2; with positive_fraction 0.5 the later epochs draw the
  // (augmented) positives as often as all negatives together, without it once each.
  auto run = [](float fraction) {
    TrainerOptions o = tinyOptions();
    o.hnm.per_frame = 20;
    o.hnm.score_threshold = -5.0f;  // mine plenty, so negatives outnumber positives
    o.positive_fraction = fraction;
    o.epochs = 3;
    o.val_every = 3;
    const fs::path dir = test::freshTestDir("trainer_fraction");
    Trainer t(o, trainSet(), valSets(), dir.string());
    t.train();
    return t.history();
  };
  const auto plain = run(0.0f), balanced = run(0.5f);
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(balanced.size(), 3u);
  // Epoch 1 (before mining) is the same example list either way: balanced by construction.
  EXPECT_EQ(plain[0].examples, balanced[0].examples);
  const EpochRecord& p = plain[2];
  const EpochRecord& b = balanced[2];
  ASSERT_GT(p.negatives, 2 * p.positives) << "mining did not outnumber the positives";
  EXPECT_EQ(p.examples, p.positives + p.negatives);
  // Positives drawn about negatives / positives times each (rounding per example).
  EXPECT_EQ(b.negatives, p.negatives);
  const double drawn_pos = static_cast<double>(b.examples - b.negatives);
  EXPECT_NEAR(drawn_pos / static_cast<double>(b.examples), 0.5, 0.05);
}
