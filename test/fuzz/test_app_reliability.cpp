// The apps on hostile input, as a user with messy data would run them: exit codes of
// apps/common/app_common.h (0 ok, 1 error, 2 usage, 3 batch with failed inputs), every message
// naming the file or option at fault, batches that skip a bad input and go on, the evaluator's
// result-file count, the simulator's resume manifest, and write failures.  Each case failed
// before the reliability fixes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "common/app_run_test_support.h"
#include "common/dirs_test_support.h"
#include "common/files_test_support.h"

namespace fs = std::filesystem;

namespace {

using pcl_vote3deep::test::slurp;
using pcl_vote3deep::test::writeText;

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

using pcl_vote3deep::test::AppRun;
using pcl_vote3deep::test::contains;
using pcl_vote3deep::test::run;

const std::string kFeatures = VOTE3DEEP_FEATURES_APP;
const std::string kBev = VOTE3DEEP_BEV_APP;
const std::string kEval = VOTE3DEEP_EVAL_APP;
const std::string kSimulate = VOTE3DEEP_SIMULATE_APP;

}  // namespace

TEST(AppReliability, FeaturesOnHostilePcdAndFullDisk) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("app_rel_features");
  const fs::path co = dir / "co.pcd";
  writeText(co,
            "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 "
            "4611686018427387904\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA binary\n" +
                std::string(64, '\0'));
  const AppRun a = run(kFeatures + " " + co.string() + " " + (dir / "o.pcd").string());
  EXPECT_RUN(a, 1, "vote3deep_features: error: ", "co.pcd", "COUNT");  // was: exit 139
  // An empty result written to a full disk (/dev/full): was exit 0 and a 0-byte file.
  fs::create_symlink("/dev/full", dir / "full.pcd");
  const AppRun c = run(kFeatures + " " + kSample + "/velodyne/000000.bin " +
                       (dir / "full.pcd").string() + " --crop 900 900 900 901 901 901");
  EXPECT_RUN(c, 1, "full.pcd", "write failed");
  // A 1 GiB scan under a 600 MB address-space limit: was only "std::bad_alloc".
  { std::ofstream f(dir / "big.bin", std::ios::binary); }
  fs::resize_file(dir / "big.bin", std::uintmax_t(1) << 30);  // sparse
  EXPECT_RUN(run("ulimit -v 600000; " + kFeatures + " " + (dir / "big.bin").string() + " " +
                 (dir / "o.pcd").string()),
             1, "vote3deep_features: error: ", "big.bin", "out of memory");
  fs::remove(dir / "big.bin");
  const AppRun d = run(kFeatures + " " + kSample + "/velodyne/000000.bin " +
                       (dir / "o.pcd").string() + " --cell 0");
  EXPECT_RUN(d, 2, "usage error", "--cell");
}

TEST(AppReliability, BevSkipsABadInputAndNamesIt) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("app_rel_bev");
  writeText(dir / "truncated.bin", "0123456789");
  // A file name holding ':' is a file, not DIR:ID.
  fs::create_directories(dir / "scans");
  fs::copy_file(kSample + "/velodyne/000002.bin", dir / "scans" / "run:7.bin");
  const fs::path png = dir / "bev.png";
  const AppRun a =
      run(kBev + " --out " + png.string() + " " + kSample + ":000000 " +
          (dir / "truncated.bin").string() + " " + (dir / "scans" / "run:7.bin").string());
  EXPECT_RUN(a, 3, "truncated.bin", "multiple of 16", "(skipped)", "1 of 3 inputs failed",
             "run:7.bin: 1");
  EXPECT_GT(fs::file_size(png), 1000u);
  const AppRun b = run(kBev + " --out " + png.string() + " " + (dir / "truncated.bin").string());
  EXPECT_RUN(b, 1, "truncated.bin", "nothing written");
  const AppRun c =
      run(kBev + " --resolution 1e-5 --out " + png.string() + " " + kSample + ":000000");
  EXPECT_RUN(c, 2, "--resolution");  // was: std::bad_alloc
  const AppRun d = run(kBev + " --out " + png.string() + " nosuchdir:000001");
  EXPECT_RUN(d, 1, "nosuchdir:000001", "neither a file nor DIR:ID");
}

TEST(AppReliability, EvaluatorCountsResultFilesAndRefusesNone) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("app_rel_eval");
  const std::string gt = kSample + "/label_2";
  // Results named 0.txt .. 7.txt: no ground-truth frame has one (was AP 0 and exit 0).
  fs::create_directories(dir / "unpadded");
  int i = 0;
  for (const auto& e : fs::directory_iterator(gt))
    fs::copy_file(e.path(), dir / "unpadded" / (std::to_string(i++) + ".txt"));
  const AppRun a = run(kEval + " --gt " + gt + " --results " + (dir / "unpadded").string());
  EXPECT_RUN(a, 1, "unpadded", "none of the 8 ground-truth frames has a result file");
  fs::create_directories(dir / "empty");
  EXPECT_RUN(run(kEval + " --gt " + gt + " --results " + (dir / "empty").string()), 1,
             "none of the 8");
  fs::create_directories(dir / "one");
  {  // a result file: the label lines with a score
    std::ifstream in(gt + "/000000.txt");
    std::ofstream o(dir / "one" / "000000.txt");
    for (std::string line; std::getline(in, line);) o << line << " 1\n";
  }
  const AppRun b =
      run(kEval + " --gt " + gt + " --results " + (dir / "one").string() + " --metric bev");
  EXPECT_RUN(b, 0, "result files: 1 of 8");
  // An empty split file is blamed, not the ground-truth folder.
  writeText(dir / "split.txt", "\n\n");
  const AppRun c = run(kEval + " --gt " + gt + " --results " + (dir / "one").string() +
                       " --split " + (dir / "split.txt").string());
  EXPECT_RUN(c, 1, "split.txt", "lists no frame ids");
  // A junk PNG in --image-dir is an error, not a silent 1242x375.
  fs::create_directories(dir / "images");
  writeText(dir / "images" / "000000.png", "not a png at all");
  const AppRun d =
      run(kEval + " --gt " + gt + " --results " + (dir / "one").string() + " --calib " + kSample +
          "/calib --project-3d --image-dir " + (dir / "images").string());
  EXPECT_RUN(d, 1, "000000.png", "not a readable PNG");
  // PR-curve CSV and JSON written to a full disk.
  fs::create_directories(dir / "plots");
  fs::create_symlink("/dev/full", dir / "plots" / "bev_car.csv");
  const AppRun e = run(kEval + " --gt " + gt + " --results " + (dir / "one").string() +
                       " --metric bev --plots " + (dir / "plots").string());
  EXPECT_RUN(e, 1, "bev_car.csv", "write failed");
  EXPECT_RUN(
      run(kEval + " --gt " + gt + " --results " + (dir / "one").string() + " --json /dev/full"), 1,
      "/dev/full", "write failed");
  EXPECT_RUN(run(kEval + " --gt " + gt + " --results " + (dir / "one").string() + " --metric foo"),
             2, "usage error", "--metric");
}

TEST(AppReliability, SimulateOptionsAndConfigErrorsNameTheirSource) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("app_rel_sim_opts");
  const std::string out = (dir / "out").string();
  EXPECT_RUN(run(kSimulate + " --out " + out + " --frames 1 --seed -1"), 2, "--seed '-1'",
             "negative");
  const AppRun f = run("timeout 10 " + kSimulate + " --out " + out + " --frames 2000000000");
  EXPECT_RUN(f, 2, "--frames '2000000000'", "out of range");
  EXPECT_RUN(run(kSimulate + " --out " + out + " --frames 1 --threads 0"), 2, "--threads");
  writeText(dir / "big.json", "{\"train_fraction\": 1e400}");
  EXPECT_RUN(
      run(kSimulate + " --out " + out + " --frames 1 --config " + (dir / "big.json").string()), 1,
      "big.json");
  EXPECT_FALSE(fs::exists(dir / "out" / "velodyne" / "000000.bin"));
}

TEST(AppReliability, SimulateResumeChecksSettingsAndWholeFrames) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("app_rel_sim_resume");
  const std::string out = (dir / "d").string();
  const std::string base = kSimulate + " --out " + out + " --frames 2 --threads 2";
  EXPECT_RUN(run(base + " --seed 7"), 0, "wrote 2 frames");
  const std::string frame1 = slurp(dir / "d" / "velodyne" / "000001.bin");
  // Another seed over it: refused (was: old frames kept, seeds mixed), then --overwrite.
  const AppRun a = run(base + " --seed 8");
  EXPECT_RUN(a, 1, "vote3deep_dataset.json", "other settings", "/seed", "--overwrite");
  EXPECT_EQ(slurp(dir / "d" / "velodyne" / "000001.bin"), frame1);
  EXPECT_RUN(run(base + " --seed 8 --overwrite"), 0, "wrote 2 frames (0 already complete");
  EXPECT_NE(slurp(dir / "d" / "velodyne" / "000001.bin"), frame1);
  EXPECT_RUN(run(base + " --seed 7 --overwrite"), 0, "wrote 2 frames");
  EXPECT_EQ(slurp(dir / "d" / "velodyne" / "000001.bin"), frame1);
  // A folder written by another simulator revision (same settings, other frames): refused.
  {
    const fs::path manifest = dir / "d" / "vote3deep_dataset.json";
    const std::string m = slurp(manifest);
    const std::string key = "\"simulator_revision\":";
    const std::size_t at = m.find(key);
    ASSERT_NE(at, std::string::npos) << m.substr(0, 200);
    std::string older = m;
    const std::size_t v = older.find_first_of("0123456789", at + key.size());
    older.replace(v, older.find_first_not_of("0123456789", v) - v, "1");
    writeText(manifest, older);
    EXPECT_RUN(run(base + " --seed 7"), 1, "other settings", "/simulator_revision", "--overwrite");
    writeText(manifest, m);
  }
  // A truncated .bin (100 bytes, and one cut at a multiple of 16) is redone, not trusted.
  fs::resize_file(dir / "d" / "velodyne" / "000001.bin", 100);
  EXPECT_RUN(run(base + " --seed 7"), 0, "wrote 1 frames (1 already complete, skipped; 1 damaged");
  EXPECT_EQ(slurp(dir / "d" / "velodyne" / "000001.bin"), frame1);
  fs::resize_file(dir / "d" / "velodyne" / "000001.bin", 16 * 1000);
  EXPECT_RUN(run(base + " --seed 7"), 0, "1 damaged, redone");
  EXPECT_EQ(slurp(dir / "d" / "velodyne" / "000001.bin"), frame1);
  writeText(dir / "d" / "label_2" / "000000.txt", "Car 0 0\n");
  EXPECT_RUN(run(base + " --seed 7"), 0, "1 damaged, redone");
  // --out over a copy of real KITTI: refused (was: the real frames counted as finished).
  const fs::path real = dir / "real";
  for (const char* sub : {"velodyne", "label_2", "calib"}) {
    fs::create_directories(real / sub);
    const std::string ext = std::string(sub) == "velodyne" ? ".bin" : ".txt";
    for (const char* id : {"000000", "000001"})
      fs::copy_file(kSample + "/" + sub + "/" + id + ext, real / sub / (std::string(id) + ext));
  }
  const AppRun b = run(kSimulate + " --out " + real.string() + " --frames 2");
  EXPECT_RUN(b, 1, "real", "no manifest");
  EXPECT_TRUE(fs::exists(real / "velodyne" / "000000.bin"));
}

TEST(AppReliability, HybridBatchSkipsBadAndEmptyBackgrounds) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("app_rel_hybrid");
  const fs::path bg = dir / "bg";
  fs::create_directories(bg);
  fs::copy_file(kSample + "/velodyne/000000.bin", bg / "a.bin");
  writeText(bg / "b.bin", std::string(100, 'x'));  // truncated
  std::string nan_scan;
  const float nan = std::nanf("");
  for (int i = 0; i < 50; ++i)
    nan_scan.append(reinterpret_cast<const char*>(&nan), 4)
        .append(reinterpret_cast<const char*>(&nan), 4)
        .append(reinterpret_cast<const char*>(&nan), 4)
        .append(reinterpret_cast<const char*>(&nan), 4);
  writeText(bg / "c.bin", nan_scan);  // all NaN
  const std::string out = (dir / "out").string();
  const AppRun a = run(kSimulate + " --out " + out + " --frames 3 --background " + bg.string());
  EXPECT_RUN(a, 3, "b.bin", "multiple of 16", "c.bin", "no finite points", "(skipped)",
             "2 of 3 frames failed", "wrote 1 frames");
  // The progress line is ended before each message (they were glued).
  EXPECT_FALSE(std::regex_search(a.out, std::regex("ETA[^\\n]*vote3deep_simulate: error")))
      << a.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "velodyne" / "000000.bin"));
  EXPECT_FALSE(fs::exists(dir / "out" / "velodyne" / "000001.bin"));
  const std::string train =
      slurp(dir / "out" / "ImageSets" / "train.txt") + slurp(dir / "out" / "ImageSets" / "val.txt");
  EXPECT_EQ(train, "000000\n");  // failed frames are not listed
}

#ifdef VOTE3DEEP_BENCH_APP
TEST(AppReliability, BenchRefusesBadListsAndCases) {
  const std::string bench = VOTE3DEEP_BENCH_APP;
  EXPECT_RUN(run(bench + " --threads 1,abc"), 2, "--threads",
             "'abc' is not an integer");                        // was: stoi
  EXPECT_RUN(run(bench + " --cases xyz"), 2, "--cases 'xyz'");  // was: nothing, exit 0
  EXPECT_RUN(run(bench + " --threads 0"), 2, "--threads");
}
#endif
