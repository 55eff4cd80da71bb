// Careless input through the apps, round two (issue 37; issue 36 item 1): an own 0-255 PCD on
// the first try (refused before: "none of the 1 frames could be read"), a 0-100 cloud (scaled by
// a guess before), clouds in camera axes or from a higher mount and constant intensities (other
// detections without a word before), a PCD VIEWPOINT (ignored without a word), an output that
// cannot be written ("could not be read" before), a training run into its data folder and a
// training frame without its cloud (both silent before), a simulation onto a full disk (its
// .partial files left behind).
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/app_run_test_support.h"
#include "common/dirs_test_support.h"
#include "common/files_test_support.h"
#include "pcl_vote3deep/io/pcd_file.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

using pcl_vote3deep::test::AppRun;
using pcl_vote3deep::test::run;
using pcl_vote3deep::test::slurp;
using pcl_vote3deep::test::writeText;

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";
const std::string kDetect = VOTE3DEEP_DETECT_APP;
const std::string kDemo = VOTE3DEEP_DEMO_APP;
const std::string kTrain = VOTE3DEEP_TRAIN_APP;
const std::string kSimulate = VOTE3DEEP_SIMULATE_APP;

fs::path scratch() {
  return test::freshTestDir(std::string("careless_apps_round2_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

pcl::PointCloud<pcl::PointXYZI> frame(const std::string& id) {
  pcl::PointCloud<pcl::PointXYZI> c;
  loadPointCloud(kSample + "/velodyne/" + id + ".bin", c);
  return c;
}

/// Times the detector's --classes Car run on `in` with `args` into `out`.
std::string detect(const std::string& in, const fs::path& out, const std::string& args = "") {
  return kDetect + " " + in + " -o " + out.string() + " " + args;
}

std::size_t occurrences(const std::string& s, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = s.find(needle); p != std::string::npos; p = s.find(needle, p + 1)) ++n;
  return n;
}

}  // namespace

// Issue 36 item 1: a 0-255 PCD copy of a bundled frame, through vote3deep_detect with no option,
// gives the .bin's result lines byte for byte (refused before), and says once per run which
// scale it took and the option that fixes it.  --intensity-scale 1 keeps the refusal.
TEST(CarelessAppsRound2, ZeroTo255PcdGivesTheBinsResultsWithNoOption) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "pcd255");
  for (const char* id : {"000000", "000001"}) {
    pcl::PointCloud<pcl::PointXYZI> c = frame(id);
    for (auto& p : c) p.intensity *= 255.0f;
    savePcdBinary((dir / "pcd255" / (std::string(id) + ".pcd")).string(), c);
  }
  EXPECT_RUN(run(detect(kSample + "/velodyne/000000.bin " + kSample + "/velodyne/000001.bin",
                        dir / "ref")),
             0);
  const AppRun r = run(detect((dir / "pcd255").string(), dir / "pcd"));
  EXPECT_RUN(r, 0, "intensities taken as [0, 255]", "--intensity-scale 255", "--intensity-scale 1");
  EXPECT_EQ(occurrences(r.out, "intensities taken as"), 1u) << r.out;  // once per run
  for (const char* id : {"000000.txt", "000001.txt"}) {
    EXPECT_FALSE(slurp(dir / "ref" / id).empty());
    EXPECT_EQ(slurp(dir / "pcd" / id), slurp(dir / "ref" / id)) << id;
  }
  EXPECT_RUN(run(detect((dir / "pcd255").string(), dir / "strict", "--intensity-scale 1")), 1,
             "000000.pcd", "not on the scale given [0, 1]", "--intensity-scale 255");
  // The demo too (the README's second command).
  const AppRun demo = run(kDemo + " " + (dir / "pcd255" / "000000.pcd").string() + " -o " +
                          (dir / "demo").string());
  EXPECT_RUN(demo, 0, "intensities taken as [0, 255]");
  // The .bin beside it (no calib, labels or image siblings, as for the PCD).
  fs::copy_file(kSample + "/velodyne/000000.bin", dir / "000000.bin");
  const AppRun demo_ref =
      run(kDemo + " " + (dir / "000000.bin").string() + " -o " + (dir / "demo_ref").string());
  const auto table = [](const std::string& out) {
    return out.substr(out.find("class "), out.find("wrote") - out.find("class "));
  };
  ASSERT_EQ(demo_ref.code, 0) << demo_ref.out;
  EXPECT_EQ(table(demo.out), table(demo_ref.out));
}

// Row 3: a 0-100 cloud was scaled as 0-255 by auto and by the refusal's advice (109 detections
// instead of 86).  Auto now refuses it naming the largest value and both scales; 100 is right.
TEST(CarelessAppsRound2, ZeroTo100CloudIsAmbiguous) {
  const fs::path dir = scratch();
  pcl::PointCloud<pcl::PointXYZI> c = frame("000000");
  for (auto& p : c) p.intensity *= 100.0f;
  savePcdBinary((dir / "000000.pcd").string(), c);
  EXPECT_RUN(run(detect((dir / "000000.pcd").string(), dir / "auto")), 1, "000000.pcd",
             "largest value 99", "--intensity-scale 100", "--intensity-scale 255");
  EXPECT_RUN(run(detect((dir / "000000.pcd").string(), dir / "s100", "--intensity-scale 100")), 0);
  EXPECT_RUN(run(detect(kSample + "/velodyne/000000.bin", dir / "ref")), 0);
  EXPECT_EQ(slurp(dir / "s100" / "000000.txt"), slurp(dir / "ref" / "000000.txt"));
}

// Rows 6, 11, 12: a constant intensity, a camera-axis cloud, a sensor mounted 1 m higher and a
// PCD VIEWPOINT gave other (or the same) detections without a word.
TEST(CarelessAppsRound2, InputWarningsNameTheFix) {
  const fs::path dir = scratch();
  const pcl::PointCloud<pcl::PointXYZI> c = frame("000000");
  pcl::PointCloud<pcl::PointXYZI> camera = c, higher = c, flat = c;
  for (auto& p : camera) p = pcl::PointXYZI(-p.y, -p.z, p.x, p.intensity);
  for (auto& p : higher) p.z -= 1.0f;
  for (auto& p : flat) p.intensity = 0.0f;
  savePointCloud((dir / "camera.bin").string(), camera);
  savePointCloud((dir / "higher.bin").string(), higher);
  savePointCloud((dir / "flat.bin").string(), flat);
  EXPECT_RUN(run(detect((dir / "camera.bin").string(), dir / "o1")), 0, "camera.bin: only ",
             "inside the crop volume", "--crop=", "docs/input_conventions.md");
  EXPECT_RUN(run(detect((dir / "higher.bin").string(), dir / "o2")), 0,
             "higher.bin: the ground seems to lie at z = -2.",
             "--crop=", "docs/input_conventions.md");
  EXPECT_RUN(run(detect((dir / "flat.bin").string(), dir / "o3")), 0,
             "flat.bin: every point has the intensity 0", "intensity field");
  // The bundled frames: no warning.
  const AppRun ok = run(detect(kSample + "/velodyne", dir / "o4", "--calib " + kSample + "/calib"));
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(occurrences(ok.out, "warning"), 0u) << ok.out;
  // A VIEWPOINT with a rotation and a translation.
  savePcdBinary((dir / "vp.pcd").string(), c);
  std::string bytes = slurp(dir / "vp.pcd");
  const std::size_t at = bytes.find("VIEWPOINT 0 0 0 1 0 0 0");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 23, "VIEWPOINT 1 2 0 0.7071 0 0 0.7071");
  writeText(dir / "vp.pcd", bytes);
  EXPECT_RUN(run(detect((dir / "vp.pcd").string(), dir / "o5")), 0,
             "vp.pcd: its VIEWPOINT 1 2 0 0.7071 0 0 0.7071 is not applied");
}

// Row 14: a folder that cannot be written, or a file name too long for the file system, gave
// "none of the N frames could be read".
TEST(CarelessAppsRound2, UnwritableOutputIsNamedAsSuch) {
  const fs::path dir = scratch();
  // 250 characters: the cloud's name fits the file system's 255, its result's .partial does not.
  const std::string id(248, 'f');
  fs::create_directories(dir / "in");
  fs::copy_file(kSample + "/velodyne/000000.bin", dir / "in" / (id + ".bin"));
  EXPECT_RUN(run(detect((dir / "in").string(), dir / "long")), 1, "could not be written",
             "File name too long", "none of the 1 results could be written");
  // A read-only folder (root writes anywhere, so a read-only mount stands in for it).
  fs::create_directories(dir / "ro");
  if (mount("tmpfs", (dir / "ro").c_str(), "tmpfs", MS_RDONLY, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a read-only tmpfs here (not root?): the long name case ran";
  const AppRun r = run(detect(kSample + "/velodyne/000000.bin", dir / "ro"));
  umount((dir / "ro").c_str());
  EXPECT_RUN(r, 1, "could not be written: ", "ro/.vote3deep_write_probe.partial",
             "Read-only file system");
}

// Row 18: vote3deep_train -o DATA_DIR wrote its checkpoint and PNGs into the data set.
TEST(CarelessAppsRound2, TrainingIntoItsDataFolderIsRefused) {
  const fs::path dir = scratch();
  EXPECT_RUN(run(kTrain + " " + kSample + " --val-data " + kSample + " -o " + kSample), 2,
             "-o/--output", "is an input");
  EXPECT_RUN(run(kTrain + " " + kSample + " --val-data " + kSample + " -o " + kSample + "/"), 2,
             "is an input");
  EXPECT_FALSE(fs::exists(kSample + "/run.json"));
}

// Row 13: a training frame whose velodyne file is missing was dropped without a word ("reading 7
// training frames").
TEST(CarelessAppsRound2, TrainingFrameWithoutCloudIsNamed) {
  const fs::path dir = scratch();
  fs::copy(kSample, dir / "data", fs::copy_options::recursive);
  fs::remove(dir / "data" / "velodyne" / "000003.bin");
  // One epoch on a tiny model: only the warning before training matters.
  const AppRun r = run("timeout 60 " + kTrain + " " + (dir / "data").string() + " --val-data " +
                       (dir / "data").string() + " -o " + (dir / "run").string() +
                       " --class Car --filters 2 --epochs 1 --hnm-every 0 --threads 1");
  EXPECT_TRUE(test::contains(r.out, "label_2/000003.txt: a label file without its point cloud"))
      << r.out;
  EXPECT_TRUE(test::contains(r.out, "left out of the training set")) << r.out;
}

// Row 10: vote3deep_simulate onto a full disk left one .partial per frame, filling it.  A small
// tmpfs is the full disk.
TEST(CarelessAppsRound2, SimulationOntoAFullDiskLeavesNoPartialFiles) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "disk");
  if (mount("tmpfs", (dir / "disk").c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  const AppRun r = run(kSimulate + " -n 6 -o " + (dir / "disk" / "sim").string() + " --threads 1");
  std::size_t partial = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir / "disk", ec), end; !ec && it != end;
       it.increment(ec))
    if (it->path().string().find(".partial") != std::string::npos) ++partial;
  umount((dir / "disk").c_str());
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_EQ(partial, 0u) << r.out;
  EXPECT_TRUE(test::contains(r.out, "could not be written")) << r.out;
  EXPECT_TRUE(test::contains(r.out, "No space left on device")) << r.out;
}
