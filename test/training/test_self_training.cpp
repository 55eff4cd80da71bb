// Self-training (training/self_trainer.h) end to end on bundled frames: the camera-like views
// of a scan cover it and stay out of a labelled frame's camera view; pseudo-labels are written
// as KITTI frames the trainer reads; one tiny round adapts the bundled car model, the detector
// loads the result, the round's report exists, and resume skips the finished round; bad input
// is named before any work.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "common/dirs_test_support.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/camera_frustum_filter.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/training/scan_views.h"
#include "pcl_vote3deep/training/self_trainer.h"

using namespace pcl_vote3deep;
namespace fs = std::filesystem;

namespace {

const std::string kData = VOTE3DEEP_DATA_DIR;
const std::string kSample = kData + "/kitti_sample";
const std::string kCar = kData + "/models/car.v3dmodel";

KittiCalibration sampleCalibration() {
  return KittiCalibration::load(kSample + "/calib/000000.txt");
}

/// Links the listed frames of data/kitti_sample into dir as a KITTI-layout folder (labels and
/// calibration too) or, with clouds_only, as a plain folder of clouds.
void linkFrames(const fs::path& dir, const std::vector<std::string>& ids, bool clouds_only) {
  if (clouds_only) {
    fs::create_directories(dir);
    for (const auto& id : ids)
      fs::create_symlink(kSample + "/velodyne/" + id + ".bin", dir / (id + ".bin"));
    return;
  }
  for (const char* sub : {"velodyne", "label_2", "calib"}) fs::create_directories(dir / sub);
  for (const auto& id : ids) {
    fs::create_symlink(kSample + "/velodyne/" + id + ".bin", dir / "velodyne" / (id + ".bin"));
    fs::create_symlink(kSample + "/label_2/" + id + ".txt", dir / "label_2" / (id + ".txt"));
    fs::create_symlink(kSample + "/calib/" + id + ".txt", dir / "calib" / (id + ".txt"));
  }
}

/// Points on a ring around the sensor, one per degree of azimuth, 15 m away, 1 m below it.
pcl::PointCloud<pcl::PointXYZI>::Ptr ring() {
  auto c = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  for (int deg = 0; deg < 360; ++deg) {
    pcl::PointXYZI p;
    const double a = deg * kPi / 180.0;
    p.x = static_cast<float>(15.0 * std::cos(a));
    p.y = static_cast<float>(15.0 * std::sin(a));
    p.z = -1.0f;
    p.intensity = 0.0f;
    c->push_back(p);
  }
  return c;
}

/// Which ring points calib's camera sees.
std::vector<bool> seen(const KittiCalibration& calib) {
  CameraFrustumFilter<pcl::PointXYZI> f;
  f.setCalibration(calib);
  f.setInputCloud(ring());
  pcl::Indices in;
  f.filter(in);
  std::vector<bool> out(360, false);
  for (const auto i : in) out[static_cast<std::size_t>(i)] = true;
  return out;
}

std::vector<char> bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

SelfTrainingOptions tinyOptions() {
  SelfTrainingOptions o;
  o.fine_tune.class_name = "Car";
  o.fine_tune.init_model = kCar;
  o.fine_tune.model = 'B';
  o.fine_tune.hidden_filters = 8;
  o.fine_tune.epochs = 1;
  o.fine_tune.hnm_every = 1;
  o.fine_tune.hnm.per_frame = 3;
  o.fine_tune.hnm.score_threshold = -1.0f;
  o.fine_tune.val_every = 1;
  o.fine_tune.orientations = 4;
  o.fine_tune.sgd.learning_rate = 1e-3f;
  o.fine_tune.threads = 2;
  o.fine_tune.command_line = "test_self_training";
  o.rounds = 1;
  o.pseudo.positive_threshold = 0.5f;
  o.pseudo.ignore_threshold = -0.3f;
  o.pseudo.threads = 2;
  o.bootstrap_resamples = 20;
  return o;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ScanViews, FullScanViewsCoverEveryAzimuth) {
  const KittiCalibration calib = sampleCalibration();
  const std::vector<ScanView> views = fullScanViews(calib);
  ASSERT_EQ(views.size(), 5u);  // KITTI's camera sees about 81 degrees
  std::vector<bool> any(360, false);
  for (const ScanView& v : views) {
    const std::vector<bool> s = seen(v.calibration);
    for (int d = 0; d < 360; ++d) any[d] = any[d] || s[d];
    // The view's camera looks along its azimuth: a point there projects to the image centre.
    const Eigen::Vector3d p(15.0 * std::cos(v.azimuth), 15.0 * std::sin(v.azimuth), -1.0);
    double depth = 0.0;
    const Eigen::Vector2d uv =
        v.calibration.projectRectToImage(v.calibration.velodyneToRect(p), &depth);
    EXPECT_GT(depth, 0.0);
    EXPECT_NEAR(uv.x(), calib.P[2](0, 2), 40.0) << "azimuth " << v.azimuth;
  }
  for (int d = 0; d < 360; ++d) EXPECT_TRUE(any[d]) << "azimuth " << d << " deg in no view";
}

TEST(ScanViews, OutsideViewsCoverWhatTheCameraDoesNotSee) {
  const KittiCalibration calib = sampleCalibration();
  const std::vector<bool> camera = seen(calib);
  const std::vector<ScanView> views = outsideViews(calib);
  ASSERT_EQ(views.size(), 4u);
  std::vector<bool> any = camera;
  int overlap = 0;
  for (const ScanView& v : views) {
    const std::vector<bool> s = seen(v.calibration);
    for (int d = 0; d < 360; ++d) {
      any[d] = any[d] || s[d];
      if (s[d] && camera[d]) ++overlap;
    }
  }
  for (int d = 0; d < 360; ++d) EXPECT_TRUE(any[d]) << "azimuth " << d << " deg in no view";
  // Edges touch: at most a degree of the ring each side, where views and camera meet.
  EXPECT_LE(overlap, 2);
}

TEST(PseudoLabels, ConfidentDetectionsBecomeLabelsUncertainOnesDontCare) {
  test::TempDir tmp;
  linkFrames(tmp.path() / "labelled", {"000004"}, false);
  const Model car = loadModel(kCar);
  PseudoLabelOptions po;
  po.positive_threshold = 0.5f;
  po.ignore_threshold = -0.5f;
  po.threads = 2;
  const std::string out = tmp.file("pseudo");
  // A whole scan (no labels): 5 views; a labelled frame: 4 views outside its camera's.
  UnlabelledScan whole{"w", kSample + "/velodyne/000002.bin", std::nullopt, {}};
  const PseudoLabelCounts a =
      writePseudoLabelledViews(car, whole, sampleCalibration(), "x_", out, po);
  EXPECT_EQ(a.views, 5u);
  EXPECT_GT(a.positives + a.ignored, 0u);
  const std::vector<UnlabelledScan> labelled = listUnlabelledScans(tmp.file("labelled"));
  ASSERT_EQ(labelled.size(), 1u);
  ASSERT_TRUE(labelled[0].calibration.has_value());
  const PseudoLabelCounts b =
      writePseudoLabelledViews(car, labelled[0], sampleCalibration(), "y_", out, po);
  EXPECT_EQ(b.views, 4u);
  EXPECT_EQ(b.labelled_frames, 1u);
  EXPECT_GT(b.in_labelled_view, 0u);  // the frame's own cars, detected in its camera view
  // The frames are ordinary KITTI frames; each Car line is a confident detection (its score
  // written) or a label of the frame itself; no pseudo-label is centred in the camera's view.
  const TrainingSet set = TrainingSet::load({DataFolder{out}}, "Car", {}, "training");
  EXPECT_EQ(set.frames().size(), 9u);
  std::size_t cars = 0, dont_care = 0;
  CameraFrustumFilter<pcl::PointXYZI> camera;
  camera.setCalibration(*labelled[0].calibration);
  for (const TrainingFrame& f : set.frames())
    for (const KittiObject& o : f.labels) {
      if (o.isDontCare()) {
        ++dont_care;
        continue;
      }
      ASSERT_EQ(o.type, "Car");
      ++cars;
      if (f.id.rfind("x_", 0) == 0) {
        EXPECT_TRUE(o.has_score);
        EXPECT_GE(o.score, po.positive_threshold - 1e-3f);
      } else if (o.has_score) {
        auto c = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
        pcl::PointXYZI p;
        p.getVector3fMap() = sensorBoxFromLabel(o, f.calibration).center();
        c->push_back(p);
        camera.setInputCloud(c);
        pcl::Indices in;
        camera.filter(in);
        EXPECT_TRUE(in.empty()) << f.id << ": a pseudo-label inside the labelled camera view";
      }
    }
  EXPECT_GE(cars, a.positives + b.positives);  // a label may lie in two views
  EXPECT_GE(dont_care, a.ignored + b.ignored);
}

TEST(SelfTrainer, OneTinyRoundAdaptsTheModelAndResumeSkipsIt) {
  test::TempDir tmp;
  linkFrames(tmp.path() / "train", {"000000", "000001"}, false);
  linkFrames(tmp.path() / "val", {"002155"}, false);
  linkFrames(tmp.path() / "scans", {"000003", "000004"}, true);
  SelfTrainingOptions o = tinyOptions();
  o.unlabelled = {tmp.file("scans")};
  const std::string run = tmp.file("run");
  {
    SelfTrainer st(o, {DataFolder{tmp.file("train")}}, {tmp.file("val")}, run);
    EXPECT_EQ(st.run(), 1);
    ASSERT_EQ(st.rounds().size(), 2u);  // round 0 (the start model) and round 1
    EXPECT_TRUE(st.finished());
    EXPECT_EQ(st.rounds()[1].counts.scans, 2u);
    EXPECT_EQ(st.rounds()[1].counts.views, 10u);
    EXPECT_EQ(st.rounds()[1].validation.size(), 1u);
  }
  // The round's model: the detector loads and runs it, at the start model's settings, with
  // weights the round changed.
  const fs::path model_file = fs::path(run) / "round_01" / "model.v3dmodel";
  const Model adapted = loadModel(model_file.string());
  const Model start = loadModel(kCar);
  EXPECT_EQ(adapted.metadata.orientation_bins, start.metadata.orientation_bins);
  EXPECT_EQ(adapted.metadata.score_threshold, start.metadata.score_threshold);
  EXPECT_NE(adapted.network->flatParameters(), start.network->flatParameters());
  Vote3DeepDetector<pcl::PointXYZI> detector;
  detector.addModel(adapted);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  loadPointCloud(kSample + "/velodyne/002155.bin", *cloud);
  detector.setInputCloud(cloud);
  std::vector<Detection> dets;
  EXPECT_NO_THROW(detector.detect(dets));
  EXPECT_TRUE(fs::is_regular_file(fs::path(run) / "best.v3dmodel"));
  // The reports: two rounds, repository-relative (never absolute) paths.
  for (const char* f : {"report.json", "report.md", "round_00/round.json", "round_01/round.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(run) / f)) << f;
  const auto report = nlohmann::json::parse(bytes(fs::path(run) / "report.json"));
  ASSERT_EQ(report.at("rounds").size(), 2u);
  EXPECT_TRUE(report.at("finished").get<bool>());
  for (const auto& r : report.at("rounds")) {
    EXPECT_NE(r.at("model").get<std::string>().front(), '/');
    EXPECT_EQ(r.at("validation").at(0).at("n_gt").get<int>(),
              report.at("rounds").at(0).at("validation").at(0).at("n_gt").get<int>());
  }
  const std::vector<char> md = bytes(fs::path(run) / "report.md");
  EXPECT_NE(std::string(md.begin(), md.end()).find("| 1 | `"), std::string::npos);

  // Resume: the finished rounds are read back, nothing is redone.
  const std::vector<char> model_bytes = bytes(model_file);
  const auto written = fs::last_write_time(fs::path(run) / "round_01" / "round.json");
  auto again = SelfTrainer::resume(run);
  int resumed = 0, work = 0;
  EXPECT_EQ(again->run([&](const SelfTrainingProgress& p) {
    const std::string phase = p.phase;
    if (phase == "round" && p.resumed) ++resumed;
    if (phase == "pseudo-labels" || phase == "training" || phase == "evaluation") ++work;
  }),
            0);
  EXPECT_EQ(resumed, 2);
  EXPECT_EQ(work, 0);
  EXPECT_EQ(bytes(model_file), model_bytes);
  EXPECT_EQ(fs::last_write_time(fs::path(run) / "round_01" / "round.json"), written);
  EXPECT_EQ(again->rounds().size(), 2u);

  // Interrupted after its fine-tuning, before its record: the round keeps its pseudo-labels
  // and its finished fine-tuning, and is only measured again, to the same model.
  fs::remove(fs::path(run) / "round_01" / "round.json");
  auto interrupted = SelfTrainer::resume(run);
  int labelling = 0, training = 0, measuring = 0;
  EXPECT_EQ(interrupted->run([&](const SelfTrainingProgress& p) {
    const std::string phase = p.phase;
    labelling += phase == "pseudo-labels";
    training += phase == "training";
    measuring += phase == "evaluation";
  }),
            1);
  EXPECT_EQ(labelling, 0);
  EXPECT_EQ(training, 0);
  EXPECT_EQ(measuring, 1);
  EXPECT_EQ(bytes(model_file), model_bytes);
}

TEST(SelfTrainer, BadInputIsNamedBeforeAnyWork) {
  test::TempDir tmp;
  linkFrames(tmp.path() / "train", {"000000"}, false);
  linkFrames(tmp.path() / "val", {"002155"}, false);
  const std::vector<DataFolder> train{DataFolder{tmp.file("train")}};
  const std::vector<std::string> val{tmp.file("val")};
  const auto attempt = [&](SelfTrainingOptions o) {
    return errorOf([&] { SelfTrainer(o, train, val, tmp.file("run")); });
  };
  SelfTrainingOptions o = tinyOptions();
  // An empty folder.
  fs::create_directories(tmp.path() / "empty");
  o.unlabelled = {tmp.file("empty")};
  EXPECT_NE(attempt(o).find(tmp.file("empty")), std::string::npos) << attempt(o);
  EXPECT_NE(attempt(o).find("holds no point clouds"), std::string::npos) << attempt(o);
  // A scan that is no cloud: 17 bytes are not whole KITTI points.
  fs::create_directories(tmp.path() / "bad");
  std::ofstream(tmp.file("bad/broken.bin")) << "not a point cloud";
  o.unlabelled = {tmp.file("bad")};
  EXPECT_NE(attempt(o).find("broken.bin"), std::string::npos) << attempt(o);
  // A validation frame among the scans.
  linkFrames(tmp.path() / "with_val", {"000003", "002155"}, true);
  o.unlabelled = {tmp.file("with_val")};
  EXPECT_NE(attempt(o).find("validation frames are never pseudo-labelled"), std::string::npos)
      << attempt(o);
  // A start model of another class.
  linkFrames(tmp.path() / "scans", {"000003"}, true);
  o.unlabelled = {tmp.file("scans")};
  o.fine_tune.init_model = kData + "/models/pedestrian.v3dmodel";
  EXPECT_NE(attempt(o).find("pedestrian.v3dmodel detects Pedestrian, not Car"), std::string::npos)
      << attempt(o);
  EXPECT_FALSE(fs::exists(tmp.path() / "run"));  // nothing was written
  // No self-training run to resume.
  EXPECT_NE(errorOf([&] { SelfTrainer::resume(tmp.file("train")); }).find("selftrain.json"),
            std::string::npos);
}
