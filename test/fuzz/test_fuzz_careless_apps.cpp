// Foreign and careless input through the apps (issue 28), as a user with another sensor's data
// or a messy folder would run them: 0-255 intensity, clouds without intensity, clouds with
// nothing usable, label folders given as results, byte-order marks, duplicated split ids,
// class names with typos, options ignored on --resume, damaged result files, outputs that are
// inputs, run folders overwritten, link loops, raw library messages, batches where every input
// is bad, and zero crop volumes.  Each case gave a silently wrong answer before the fix.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/app_run_test_support.h"
#include "common/dirs_test_support.h"
#include "common/files_test_support.h"
#include "pcl_vote3deep/io/pcd_file.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

using pcl_vote3deep::test::slurp;
using pcl_vote3deep::test::writeText;

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
const std::string kDetect = VOTE3DEEP_DETECT_APP;
const std::string kEval = VOTE3DEEP_EVAL_APP;
const std::string kTrain = VOTE3DEEP_TRAIN_APP;

using pcl_vote3deep::test::AppRun;
using pcl_vote3deep::test::contains;
using pcl_vote3deep::test::run;

fs::path scratch() {
  return test::freshTestDir(std::string("careless_apps_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

/// Detections per class in a result file.
std::map<std::string, int> classCounts(const fs::path& result) {
  std::map<std::string, int> n;
  for (const KittiObject& o : readKittiResults(result.string())) ++n[o.type];
  return n;
}

/// The first `n` points of KITTI frame 000000 (a quick cloud for the refusal checks).
pcl::PointCloud<pcl::PointXYZI> someKittiPoints(std::size_t n) {
  pcl::PointCloud<pcl::PointXYZI> c;
  loadPointCloud(kSample + "/velodyne/000000.bin", c);
  c.resize(std::min(n, c.size()));
  return c;
}

std::string detect(const std::string& args) { return kDetect + " --classes Car " + args; }

}  // namespace

// Row 1: 0-255 intensity turned 13 detections on frame 000000 into 1,690, exit 0.
TEST(FuzzCarelessApps, IntensityOffTheModelsScaleIsRefusedAndMappedOnRequest) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "x255");
  pcl::PointCloud<pcl::PointXYZI> c;
  loadPointCloud(kSample + "/velodyne/000000.bin", c);
  for (auto& p : c) p.intensity *= 255.0f;
  savePointCloud((dir / "x255" / "000000.bin").string(), c);
  EXPECT_RUN(run(kDetect + " " + kSample + "/velodyne/000000.bin -o " + (dir / "ref").string()), 0);
  // --intensity-scale 1 is strict; the default (auto) scales the cloud (issue 36).
  EXPECT_RUN(run(kDetect + " " + (dir / "x255").string() + " --intensity-scale 1 -o " +
                 (dir / "refused").string()),
             1, "000000.bin", "intensity range seen [0, 2", "--intensity-scale 255");
  EXPECT_FALSE(fs::exists(dir / "refused" / "000000.txt"));
  const auto reference = classCounts(dir / "ref" / "000000.txt");
  for (const char* scale : {"255", "auto", ""}) {
    const std::string out = (dir / (std::string("scale") + scale)).string();
    EXPECT_RUN(
        run(kDetect + " " + (dir / "x255").string() +
            (*scale ? std::string(" --intensity-scale ") + scale : std::string()) + " -o " + out),
        0);
    EXPECT_EQ(classCounts(fs::path(out) / "000000.txt"), reference) << scale;
  }
  // A Velodyne-driver PCD: x y z intensity ring time, intensity as U1.
  std::ostringstream pcd;
  pcd << "VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 1 2 4\nTYPE F F F U U "
         "F\nCOUNT 1 1 1 1 1 1\nWIDTH "
      << c.size() << "\nHEIGHT 1\nPOINTS " << c.size() << "\nDATA ascii\n";
  for (const auto& p : c)
    pcd << p.x << ' ' << p.y << ' ' << p.z << ' ' << static_cast<int>(p.intensity + 0.5f)
        << " 7 0.01\n";
  fs::create_directories(dir / "velodyne_pcd");
  writeText(dir / "velodyne_pcd" / "000000.pcd", pcd.str());
  EXPECT_RUN(run(kDetect + " " + (dir / "velodyne_pcd").string() + " --intensity-scale 1 -o " +
                 (dir / "pcd_refused").string()),
             1, "000000.pcd", "--intensity-scale 255");
  EXPECT_RUN(run(kDetect + " " + (dir / "velodyne_pcd").string() + " --intensity-scale auto -o " +
                 (dir / "pcd").string()),
             0);
  // Rounded to whole 8-bit steps, the features move a little: the count stays near 13.
  int total = 0, reference_total = 0;
  for (const auto& [cls, n] : classCounts(dir / "pcd" / "000000.txt")) total += n;
  for (const auto& [cls, n] : reference) reference_total += n;
  EXPECT_NEAR(total, reference_total, 3);
}

// Row 2: a cloud without intensity was read as intensity 0 (28 detections instead of 13).
TEST(FuzzCarelessApps, CloudWithoutIntensityNeedsAnExplicitConstant) {
  const fs::path dir = scratch();
  const pcl::PointCloud<pcl::PointXYZI> c = someKittiPoints(3000);
  pcl::PointCloud<pcl::PointXYZ> xyz;
  for (const auto& p : c) xyz.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  savePcdBinary((dir / "xyz.pcd").string(), xyz);
  EXPECT_RUN(run(detect((dir / "xyz.pcd").string() + " -o " + (dir / "a").string())), 1, "xyz.pcd",
             "no intensity field", "--intensity-constant");
  EXPECT_RUN(run(detect((dir / "xyz.pcd").string() + " --intensity-constant 0.3 -o " +
                        (dir / "b").string())),
             0);
  EXPECT_TRUE(fs::exists(dir / "b" / "xyz.txt"));
}

// Row 3: an empty cloud, or one in millimetres or 500 m away, gave 0 detections and no word.
TEST(FuzzCarelessApps, FrameWithNothingUsableIsReported) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "in");
  writeText(dir / "in" / "empty.bin", "");
  pcl::PointCloud<pcl::PointXYZI> far = someKittiPoints(3000);
  for (auto& p : far) p.x += 500.0f;
  savePointCloud((dir / "in" / "far.bin").string(), far);
  pcl::PointCloud<pcl::PointXYZI> mm = someKittiPoints(3000);
  for (auto& p : mm) p.x *= 1000.0f, p.y *= 1000.0f, p.z *= 1000.0f;
  savePointCloud((dir / "in" / "mm.bin").string(), mm);
  const AppRun r = run(detect((dir / "in").string() + " -o " + (dir / "out").string()));
  EXPECT_RUN(
      r, 0, "empty.bin: 0 points read, 0 dropped (not finite), 0 outside the crop volume, 0 remain",
      "far.bin: 3000 points read, 0 dropped (not finite), 3000 outside the crop volume, 0 remain",
      "mm.bin: 3000 points read");
  // Still results: a frame with no points is a frame with no detections.
  EXPECT_EQ(slurp(dir / "out" / "empty.txt"), "");
  EXPECT_TRUE(fs::exists(dir / "out" / "far.txt"));
}

// Rows 4, 5, 6, 7: the evaluator on a label folder as results (15 fields), a byte-order mark, a
// split listing an id twice, an inverted 2D box.
TEST(FuzzCarelessApps, EvaluatorRefusesResultsWithoutScoresDuplicatesAndInvertedBoxes) {
  const fs::path dir = scratch();
  const std::string gt = kSample + "/label_2";
  EXPECT_RUN(run(kEval + " --gt " + gt + " --results " + gt), 1, "000000.txt:1", "16 fields");
  fs::create_directories(dir / "res");
  std::string lines;
  for (const KittiObject& o : readKittiLabels(gt + "/000000.txt")) {
    KittiObject r = o;
    r.has_score = true;
    r.score = 1.0f;
    lines += formatKittiLabelLine(r) + "\n";
  }
  writeText(dir / "res" / "000000.txt", "\xEF\xBB\xBF" + lines);
  writeText(dir / "one.txt", "000000\n");
  const AppRun with_bom = run(kEval + " --gt " + gt + " --results " + (dir / "res").string() +
                              " --split " + (dir / "one.txt").string());
  writeText(dir / "res" / "000000.txt", lines);
  const AppRun without = run(kEval + " --gt " + gt + " --results " + (dir / "res").string() +
                             " --split " + (dir / "one.txt").string());
  EXPECT_EQ(with_bom.code, 0) << with_bom.out;
  EXPECT_EQ(with_bom.out, without.out);  // the first object is no longer lost
  writeText(dir / "twice.txt", "000000\n000001\n000000\n");
  EXPECT_RUN(run(kEval + " --gt " + gt + " --results " + (dir / "res").string() + " --split " +
                 (dir / "twice.txt").string()),
             1, "twice.txt:3", "000000", "listed twice");
  writeText(dir / "res" / "000000.txt",
            "Car 0.00 0 -1.57 629.75 156.40 599.41 189.25 1.73 1.82 4.43 1.00 1.65 20.00 -1.59 "
            "0.9\n");
  EXPECT_RUN(run(kEval + " --gt " + gt + " --results " + (dir / "res").string() + " --split " +
                 (dir / "one.txt").string()),
             1, "000000.txt:1", "inverted");
}

// Row 8: --refine-heading car (mis-cased) or Truck silently meant none.
TEST(FuzzCarelessApps, UnknownClassInAClassListIsAUsageError) {
  const fs::path dir = scratch();
  const std::string in = kSample + "/velodyne/000000.bin -o " + (dir / "o").string();
  EXPECT_RUN(run(detect(in + " --refine-heading car")), 2, "--refine-heading 'car'");
  EXPECT_RUN(run(detect(in + " --refine-centre Car,Truck")), 2, "--refine-centre 'Truck'");
  EXPECT_RUN(run(detect(in + " --refine-box car")), 2, "--refine-box 'car'");
  EXPECT_FALSE(fs::exists(dir / "o" / "000000.txt"));
}

// Rows 9, 13, 16: training options ignored on --resume; --out over a run; --out naming a file;
// a --train list with an unknown id.
TEST(FuzzCarelessApps, TrainingRefusesIgnoredOptionsAndOverwrites) {
  const fs::path dir = scratch();
  EXPECT_RUN(run(kTrain + " --resume " + (dir / "run").string() + " --class Pedestrian"), 2,
             "--class");
  EXPECT_RUN(run(kTrain + " --resume " + (dir / "run").string() + " --learning-rate 0.5"), 2,
             "--learning-rate");
  fs::create_directories(dir / "run");
  writeText(dir / "run" / "run.json", "{}");
  EXPECT_RUN(run(kTrain + " --data " + kSample + " --val-data " + kSample + " --out " +
                 (dir / "run").string()),
             2, "holds a training run", "--overwrite");
  EXPECT_EQ(slurp(dir / "run" / "run.json"), "{}");
  writeText(dir / "file", "x");
  EXPECT_RUN(run(kTrain + " --data " + kSample + " --val-data " + kSample + " --out " +
                 (dir / "file").string()),
             1, "vote3deep_train: error: ", "file: exists and is not a folder");
  writeText(dir / "ids.txt", "000000\n999999\n");
  EXPECT_RUN(run(kTrain + " --data " + kSample + " --val-data " + kSample + " --train " +
                 (dir / "ids.txt").string() + " --out " + (dir / "new").string()),
             1, "ids.txt: ", "999999");
  EXPECT_RUN(run(kTrain + " --data " + kSample + " --val-data " + kSample +
                 " --threads 100000 --out " + (dir / "new").string()),
             2, "--threads");
  EXPECT_RUN(run(kTrain + " --data " + kSample + " --val-data " + kSample + " --class car --out " +
                 (dir / "new").string()),
             2, "--class 'car'");
}

// Row 11: a result cut mid-line (or holding "Car 0 0 0") counted as done and was never redone.
TEST(FuzzCarelessApps, DamagedResultIsRedone) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "in");
  savePointCloud((dir / "in" / "a.bin").string(), someKittiPoints(3000));
  savePointCloud((dir / "in" / "b.bin").string(), someKittiPoints(3000));
  fs::create_directories(dir / "out");
  writeText(dir / "out" / "a.txt", "Car 0 0 0\n");
  writeText(dir / "out" / "b.txt", "");  // a valid result: no detections
  const AppRun r = run(detect((dir / "in").string() + " -o " + (dir / "out").string()));
  EXPECT_RUN(r, 0, "a.txt", "does not parse", "1 detected, 1 skipped");
  EXPECT_NO_THROW(readKittiResults((dir / "out" / "a.txt").string()));
}

// Row 12: --stats naming an input cloud overwrote it with JSON.
TEST(FuzzCarelessApps, OutputThatIsAnInputIsRefused) {
  const fs::path dir = scratch();
  savePointCloud((dir / "a.bin").string(), someKittiPoints(3000));
  const std::string before = slurp(dir / "a.bin");
  EXPECT_RUN(run(detect((dir / "a.bin").string() + " -o " + (dir / "o").string() + " --stats " +
                        (dir / "a.bin").string())),
             2, "--stats", "is an input");
  EXPECT_EQ(slurp(dir / "a.bin"), before);
}

// Rows 14, 15, 17: a link loop in a folder aborted the batch with a raw filesystem error, a
// dangling link was ignored, a loop given directly was "no such file", and a batch where
// every input is bad exited 3 with an empty output folder.
TEST(FuzzCarelessApps, LinkLoopsAndAllBadBatches) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "in");
  savePointCloud((dir / "in" / "a.bin").string(), someKittiPoints(3000));
  fs::create_symlink("loop", dir / "in" / "loop");
  fs::create_symlink("gone.bin", dir / "in" / "dangling.bin");
  EXPECT_RUN(run(detect((dir / "in").string() + " -o " + (dir / "o").string())), 3,
             "loop: is a symbolic link loop (skipped)", "dangling.bin: is a dangling symbolic link",
             "2 of 3 frames failed");
  EXPECT_TRUE(fs::exists(dir / "o" / "a.txt"));
  EXPECT_RUN(run(detect((dir / "in" / "loop").string() + " -o " + (dir / "o").string())), 1,
             "loop: is a symbolic link loop");
  fs::create_directories(dir / "bad");
  writeText(dir / "bad" / "t.bin", "0123456789");
  EXPECT_RUN(run(detect((dir / "bad").string() + " -o " + (dir / "o2").string())), 1, "t.bin",
             "none of the 1 frames could be read; nothing written");
}

// Rows 16, 18: raw library messages (a folder named x.v3dmodel, a flipped byte in a model
// header), --threads beyond the machine, a zero crop volume.
TEST(FuzzCarelessApps, ModelDamageThreadsAndCropAreOneLineErrors) {
  const fs::path dir = scratch();
  const std::string in = kSample + "/velodyne/000000.bin -o " + (dir / "o").string();
  fs::create_directories(dir / "m1" / "x.v3dmodel");
  fs::copy_file(std::string(VOTE3DEEP_DATA_DIR) + "/models/car.v3dmodel",
                dir / "m1" / "car.v3dmodel");
  EXPECT_RUN(run(detect(in + " --models " + (dir / "m1").string())), 1,
             "x.v3dmodel: is a folder, not a model file");
  fs::create_directories(dir / "m2");
  std::string bytes = slurp(std::string(VOTE3DEEP_DATA_DIR) + "/models/car.v3dmodel");
  bytes[40] ^= 0x01;
  writeText(dir / "m2" / "car.v3dmodel", bytes);
  EXPECT_RUN(run(detect(in + " --models " + (dir / "m2").string())), 1,
             "car.v3dmodel: checksum mismatch");
  EXPECT_RUN(run(detect(in + " --threads 1000")), 2, "--threads '1000'", "cores");
  EXPECT_RUN(run(detect(in + " --crop=0,0,0,0,0,0")), 2, "--crop", "zero or negative volume");
}
