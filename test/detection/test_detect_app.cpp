// vote3deep_detect end to end: result files the evaluator scores, resume, shards, a bad file in
// a batch, usage errors, and byte-identical results on the bundled frames (golden/).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/app_run_test_support.h"
#include "common/detection_test_support.h"
#include "common/dirs_test_support.h"
#include "common/files_test_support.h"
#include "pcl_vote3deep/detection/detection_json.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

using pcl_vote3deep::test::runToLog;
using pcl_vote3deep::test::slurp;
const fs::path kSample = fs::path(VOTE3DEEP_DATA_DIR) / "kitti_sample";

std::set<std::string> stems(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".txt") out.insert(e.path().stem().string());
  return out;
}

class DetectApp : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs the tests of this binary in parallel.
    dir_ = test::freshTestDir(std::string("detect_app_") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "models");
    // Two hand-built template models (see common/detection_test_support.h): scores are counts of
    // occupied cells, so real scans give some detections above these thresholds.
    const Model car = test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 60.0f);
    saveModel((dir_ / "models" / "car.v3dmodel").string(), *car.network, car.metadata);
    const Model ped = test::templateModel("Pedestrian", 0.6f, 0.6f, 1.6f, 4, 25.0f);
    saveModel((dir_ / "models" / "pedestrian.v3dmodel").string(), *ped.network, ped.metadata);
    models_ = "--models \"" + (dir_ / "models").string() + "\" --classes Car,Pedestrian";
  }
  fs::path dir_;
  std::string models_;
};
}  // namespace

TEST_F(DetectApp, WritesResultsTheEvaluatorScoresAndResumes) {
  const fs::path out = dir_ / "results";
  const std::string args = "\"" + (kSample / "velodyne").string() + "\" --calib \"" +
                           (kSample / "calib").string() + "\" " + models_ + " --output \"" +
                           out.string() + "\" --stats \"" + (dir_ / "stats.json").string() +
                           "\" --threads 2";
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP, args, dir_ / "detect.log"), 0)
      << slurp(dir_ / "detect.log");
  EXPECT_EQ(stems(out).size(), 8u);
  std::size_t lines = 0;
  for (const std::string& id : stems(out)) {
    const auto objs = readKittiLabels((out / (id + ".txt")).string());
    for (const KittiObject& o : objs) {
      EXPECT_TRUE(o.has_score);
      EXPECT_TRUE(o.type == "Car" || o.type == "Pedestrian");
      EXPECT_GE(o.bbox[0], 0.0f);
      EXPECT_LE(o.bbox[2], 1241.0f);
    }
    lines += objs.size();
  }
  EXPECT_GT(lines, 0u);
  const std::string log = slurp(dir_ / "detect.log");
  EXPECT_NE(log.find("time per frame"), std::string::npos) << log;
  EXPECT_NE(slurp(dir_ / "stats.json").find("\"total_ms\""), std::string::npos);
  // The summary records which classes had their boxes fitted and their headings refined (the
  // default for a car model whose file names no refinement: the box fit, which starts with the
  // heading search) and their centres moved onto their points (pedestrians).
  const auto stats = nlohmann::json::parse(slurp(dir_ / "stats.json"));
  EXPECT_EQ(stats.at("summary").at("refine_box"), nlohmann::json::array({"Car"}));
  EXPECT_EQ(stats.at("summary").at("refine_heading"), nlohmann::json::array({"Car"}));
  EXPECT_EQ(stats.at("summary").at("refine_centre"), nlohmann::json::array({"Pedestrian"}));
  // Every frame says how long its shared first layers took: none here (the template models are
  // one-layer Model A networks, which share nothing; SharedFirstLayer).
  ASSERT_EQ(stats.at("frames").size(), 8u);
  for (const auto& f : stats.at("frames"))
    EXPECT_EQ(f.at("shared_first_layer_ms").get<double>(), 0.0) << f.at("id");
  // The evaluator scores the results.
  ASSERT_EQ(runToLog(VOTE3DEEP_EVAL_APP,
                     "\"" + out.string() + "\" --labels \"" + (kSample / "label_2").string() +
                         "\" --metric all",
                     dir_ / "eval.log"),
            0)
      << slurp(dir_ / "eval.log");
  EXPECT_NE(slurp(dir_ / "eval.log").find("Car"), std::string::npos);
  // A second run skips every finished frame.
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP, args, dir_ / "again.log"), 0);
  EXPECT_NE(slurp(dir_ / "again.log").find("0 detected, 8 skipped"), std::string::npos)
      << slurp(dir_ / "again.log");
}

TEST_F(DetectApp, ShardsSplitTheFramesWithoutOverlap) {
  std::set<std::string> all;
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir_ / ("shard" + std::to_string(k));
    ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP,
                       "\"" + (kSample / "velodyne").string() + "\" " + models_ + " --output \"" +
                           out.string() + "\" --shard " + std::to_string(k) + "/3",
                       dir_ / "shard.log"),
              0)
        << slurp(dir_ / "shard.log");
    for (const std::string& s : stems(out)) EXPECT_TRUE(all.insert(s).second) << s;
  }
  EXPECT_EQ(all.size(), 8u);
}

TEST_F(DetectApp, BadFileIsNamedSkippedAndCounted) {
  const fs::path in = dir_ / "mixed";
  fs::create_directories(in);
  fs::copy_file(kSample / "velodyne" / "000000.bin", in / "000000.bin");
  fs::copy_file(kSample / "velodyne" / "000001.bin", in / "000002.bin");
  std::ofstream(in / "000001.bin") << "not a point cloud";  // 17 bytes: not a multiple of 16
  const fs::path out = dir_ / "mixed_out";
  const int rc =
      runToLog(VOTE3DEEP_DETECT_APP,
               "\"" + in.string() + "\" " + models_ + " --output \"" + out.string() + "\"",
               dir_ / "mixed.log");
  const std::string log = slurp(dir_ / "mixed.log");
  EXPECT_EQ(rc, 3) << log;
  EXPECT_NE(log.find("000001.bin"), std::string::npos) << log;
  EXPECT_NE(log.find("1 of 3 frames failed"), std::string::npos) << log;
  EXPECT_EQ(stems(out), (std::set<std::string>{"000000", "000002"}));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().extension(), ".txt") << "left a temporary file: " << e.path();
}

TEST_F(DetectApp, UsageAndInputErrors) {
  const std::string in = "\"" + (kSample / "velodyne").string() + "\" ";
  EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + models_, dir_ / "u1.log"), 2);  // no --output
  EXPECT_EQ(
      runToLog(VOTE3DEEP_DETECT_APP, in + models_ + " --output x --shard 3/2", dir_ / "u2.log"), 2);
  EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + models_ + " --output x --orientations abc",
                     dir_ / "u3.log"),
            2);
  EXPECT_EQ(
      runToLog(VOTE3DEEP_DETECT_APP,
               in + "--models \"" + (dir_ / "models").string() + "\" --classes Cyclist --output x",
               dir_ / "u4.log"),
      2);
  EXPECT_NE(slurp(dir_ / "u4.log").find("Cyclist"), std::string::npos);
  EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP,
                     in + models_ + " --output x --refine-heading Car,,Cyclist", dir_ / "u6.log"),
            2);
  EXPECT_NE(slurp(dir_ / "u6.log").find("--refine-heading"), std::string::npos);
  EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + models_ + " --output x --refine-centre ,Pedestrian",
                     dir_ / "u7.log"),
            2);
  EXPECT_NE(slurp(dir_ / "u7.log").find("--refine-centre"), std::string::npos);
  EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, "/nonexistent.bin " + models_ + " --output x",
                     dir_ / "u5.log"),
            1);
  EXPECT_NE(slurp(dir_ / "u5.log").find("/nonexistent.bin"), std::string::npos);
}

TEST_F(DetectApp, CropVolumeOption) {
  const fs::path frame = kSample / "velodyne" / "000000.bin";
  const std::string in = "\"" + frame.string() + "\" " + models_ + " --output ";
  // The default crop finds the template models' objects on a real scan ...
  ASSERT_EQ(
      runToLog(VOTE3DEEP_DETECT_APP, in + "\"" + (dir_ / "all").string() + "\"", dir_ / "all.log"),
      0)
      << slurp(dir_ / "all.log");
  EXPECT_FALSE(slurp(dir_ / "all" / "000000.txt").empty());
  // ... a crop below the ground keeps no point, so no detection.
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP,
                     in + "\"" + (dir_ / "none").string() + "\" --crop=-80,-80,-20,80,80,-10",
                     dir_ / "none.log"),
            0)
      << slurp(dir_ / "none.log");
  EXPECT_TRUE(fs::exists(dir_ / "none" / "000000.txt"));
  EXPECT_TRUE(slurp(dir_ / "none" / "000000.txt").empty());
  // Malformed crops are usage errors naming the option.
  for (const char* bad : {"--crop=1,2,3", "--crop=-1,-1,-1,1,1,x", "--crop=0,0,1,1,1,0"}) {
    EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + "x " + bad, dir_ / "bad.log"), 2) << bad;
    EXPECT_NE(slurp(dir_ / "bad.log").find("--crop"), std::string::npos) << bad;
  }
}

TEST_F(DetectApp, FormatJsonWritesSensorFrameBoxesTheKittiLinesNameInTheirAxes) {
  const std::string in = "\"" + (kSample / "velodyne").string() + "\" " + models_ + " -t 2 ";
  const fs::path kitti = dir_ / "kitti", json = dir_ / "json";
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + "-o \"" + kitti.string() + "\"", dir_ / "k.log"), 0)
      << slurp(dir_ / "k.log");
  // Without --calib the KITTI lines say which axes they are in.
  EXPECT_NE(slurp(dir_ / "k.log").find("no --calib: the KITTI result lines are in KITTI's axes"),
            std::string::npos)
      << slurp(dir_ / "k.log");
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + "--format json -o \"" + json.string() + "\"",
                     dir_ / "j.log"),
            0)
      << slurp(dir_ / "j.log");
  EXPECT_EQ(slurp(dir_ / "j.log").find("no --calib"), std::string::npos);
  std::size_t total = 0;
  for (const std::string& id : stems(kitti)) {
    const std::vector<KittiObject> lines = readKittiLabels((kitti / (id + ".txt")).string());
    const DetectionFrame f = readDetectionFrame((json / (id + ".json")).string());
    EXPECT_EQ(f.frame, id);
    ASSERT_EQ(f.detections.size(), lines.size()) << id;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const Detection& d = f.detections[i];
      const KittiObject& o = lines[i];
      EXPECT_EQ(d.class_name, o.type);
      EXPECT_NEAR(d.score, o.score, 0.006);
      // KITTI's axes without a calibration: x = -y_sensor, y = -z_sensor, z = x_sensor.
      EXPECT_NEAR(d.box.bottom_center.x(), o.location.z(), 0.006);
      EXPECT_NEAR(d.box.bottom_center.y(), -o.location.x(), 0.006);
      EXPECT_NEAR(d.box.bottom_center.z(), -o.location.y(), 0.006);
      EXPECT_NEAR(d.box.length, o.length, 0.006);
      EXPECT_NEAR(d.box.width, o.width, 0.006);
      EXPECT_NEAR(d.box.height, o.height, 0.006);
    }
    total += lines.size();
  }
  EXPECT_EQ(stems(kitti).size(), 8u);
  EXPECT_GT(total, 0u);
  EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + "--format xml -o x", dir_ / "f.log"), 2);
  EXPECT_NE(slurp(dir_ / "f.log").find("--format 'xml'"), std::string::npos);
}

// The refinement a model file names is what the app does by default, with the file's size
// prior; --refine-box none still turns the box fit off.
TEST_F(DetectApp, RefinementsComeFromTheModelFilesAndOptionsOverrideThem) {
  // A car model whose file asks for the box fit with a prior of long cars (6 +- 0.1 m).
  Model car = test::templateModel("Car", 4.0f, 1.6f, 1.4f, 4, 60.0f);
  car.metadata.refinement = ModelRefinement{
      BoxRefinement::kBoxFit, BoxSizePrior{{6.0f, 0.1f}, {1.63f, 0.13f}, {1.53f, 0.13f}}};
  fs::create_directories(dir_ / "long");
  saveModel((dir_ / "long" / "car.v3dmodel").string(), *car.network, car.metadata);
  const std::string in = "\"" + (kSample / "velodyne").string() + "\" --models \"" +
                         (dir_ / "long").string() + "\" -t 2 --format json ";
  auto lengths = [&](const std::string& options, const std::string& name) {
    const fs::path out = dir_ / name;
    EXPECT_EQ(runToLog(VOTE3DEEP_DETECT_APP, in + options + " -o \"" + out.string() + "\"",
                       dir_ / (name + ".log")),
              0)
        << slurp(dir_ / (name + ".log"));
    std::vector<float> all;
    for (const auto& e : fs::directory_iterator(out))
      for (const Detection& d : readDetectionFrame(e.path().string()).detections)
        all.push_back(d.box.length);
    return all;
  };
  const std::vector<float> fitted = lengths("", "fitted");
  ASSERT_FALSE(fitted.empty());
  for (float l : fitted) {  // within the file's prior: mean +- 2 sd
    EXPECT_GE(l, 5.8f - 1e-3f);
    EXPECT_LE(l, 6.2f + 1e-3f);
  }
  const std::vector<float> off = lengths("--refine-box none", "off");
  ASSERT_EQ(off.size(), fitted.size());
  for (float l : off) EXPECT_FLOAT_EQ(l, car.metadata.box.length);  // the fixed box
  EXPECT_EQ(lengths("--refine-box Car", "on"), fitted);
}

TEST_F(DetectApp, ClassesDefaultToTheModelsFolder) {
  // The folder holds a car and a pedestrian model and no cyclist: no --classes needed.
  const std::string args = "\"" + (kSample / "velodyne" / "000000.bin").string() +
                           "\" --models \"" + (dir_ / "models").string() + "\" -o \"" +
                           (dir_ / "out").string() + "\"";
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP, args, dir_ / "c.log"), 0) << slurp(dir_ / "c.log");
  EXPECT_NE(slurp(dir_ / "c.log").find("classes Car Pedestrian,"), std::string::npos)
      << slurp(dir_ / "c.log");
}

// The README's "Detect objects in your own PCD file" commands, with the bundled models: one PCD
// file, a folder of them, and the demo's picture.  A PCD holding a KITTI scan gives the same
// result lines as the scan's .bin.
TEST_F(DetectApp, ReadmeQuickStartOnOwnPcdFiles) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  loadPointCloud((kSample / "velodyne" / "000000.bin").string(), cloud);
  const fs::path scan = dir_ / "my_scan.pcd", scans = dir_ / "scans";
  savePointCloud(scan.string(), cloud);
  fs::create_directories(scans);
  savePointCloud((scans / "a.pcd").string(), cloud);
  loadPointCloud((kSample / "velodyne" / "000001.bin").string(), cloud);
  savePointCloud((scans / "b.pcd").string(), cloud);
  const auto q = [](const fs::path& p) { return "\"" + p.string() + "\""; };

  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP, q(scan) + " --output " + q(dir_ / "results"),
                     dir_ / "one.log"),
            0)
      << slurp(dir_ / "one.log");
  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP,
                     q(kSample / "velodyne" / "000000.bin") + " --output " + q(dir_ / "from_bin"),
                     dir_ / "bin.log"),
            0)
      << slurp(dir_ / "bin.log");
  const std::string from_pcd = slurp(dir_ / "results" / "my_scan.txt");
  EXPECT_FALSE(from_pcd.empty());
  EXPECT_EQ(from_pcd, slurp(dir_ / "from_bin" / "000000.txt"));

  ASSERT_EQ(runToLog(VOTE3DEEP_DETECT_APP,
                     q(scans) + " --output " + q(dir_ / "results2") +
                         " --classes Car -t 2 --stats " + q(dir_ / "stats.json"),
                     dir_ / "folder.log"),
            0)
      << slurp(dir_ / "folder.log");
  EXPECT_EQ(stems(dir_ / "results2"), (std::set<std::string>{"a", "b"}));
  for (const char* id : {"a", "b"})
    for (const KittiObject& o :
         readKittiLabels((dir_ / "results2" / (std::string(id) + ".txt")).string()))
      EXPECT_EQ(o.type, "Car");
  EXPECT_NE(slurp(dir_ / "stats.json").find("\"total_ms\""), std::string::npos);

  ASSERT_EQ(runToLog(VOTE3DEEP_DEMO_APP, q(scan) + " -o " + q(dir_ / "my_scan"), dir_ / "demo.log"),
            0)
      << slurp(dir_ / "demo.log");
  EXPECT_GT(fs::file_size(dir_ / "my_scan_bev.png"), 1000u);
}

// The bundled models on the bundled frames give exactly the checked-in result files: with each
// frame's calibration, without one, with the options that change detection overridden, and as
// sensor-frame JSON.  The commands are scripts/golden_outputs.sh's, the script that regenerates
// golden/ (README.md there).
TEST_F(DetectApp, GoldenOutputs) {
  const fs::path golden = VOTE3DEEP_GOLDEN_DIR;
  auto q = [](const fs::path& p) { return "\"" + p.string() + "\""; };
  const std::string args = "DETECT=" + q(VOTE3DEEP_DETECT_APP) + " DATA=" + q(VOTE3DEEP_DATA_DIR) +
                           " bash " + q(VOTE3DEEP_GOLDEN_SCRIPT) + " " + q(dir_);
  ASSERT_EQ(runToLog("env", args, dir_ / "g.log"), 0) << slurp(dir_ / "g.log");
  auto files = [](const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
    return out;
  };
  for (const char* variant : {"calib", "uncalibrated", "options", "json"}) {
    const std::set<std::string> want = files(golden / variant);
    ASSERT_EQ(files(dir_ / variant), want) << variant;
    ASSERT_GT(want.size(), 7u);
    for (const std::string& name : want)
      EXPECT_EQ(slurp(dir_ / variant / name), slurp(golden / variant / name))
          << variant << "/" << name << " differs from the golden file";
  }
}
