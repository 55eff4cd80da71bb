// vote3deep_eval end to end: the sample labels against themselves (tables, JSON, plots), and a
// bad result file (non-zero exit naming file and line).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/app_run_test_support.h"
#include "common/dirs_test_support.h"
#include "common/files_test_support.h"

namespace fs = std::filesystem;

namespace {

using pcl_vote3deep::test::runToLog;
using pcl_vote3deep::test::slurp;

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

fs::path tempDir(const std::string& name) { return pcl_vote3deep::test::freshTestDir(name); }

/// The sample's labels as results: each line with a score of 1 (results need 16 fields).
std::string scoredLabels(const fs::path& dir) {
  const fs::path out = dir / "scored";
  fs::create_directories(out);
  for (const auto& e : fs::directory_iterator(kSample + "/label_2")) {
    std::ifstream in(e.path());
    std::ofstream o(out / e.path().filename());
    for (std::string line; std::getline(in, line);)
      if (line.find_first_not_of(" \t\r") != std::string::npos) o << line << " 1\n";
  }
  return out.string();
}

}  // namespace

TEST(Vote3DeepEvalApp, SampleAgainstItself) {
  const fs::path dir = tempDir("eval_app_self");
  const std::string labels = kSample + "/label_2";
  const std::string scored = scoredLabels(dir);
  const int rc = runToLog(VOTE3DEEP_EVAL_APP,
                          "--gt " + labels + " --results " + scored + " --json " +
                              (dir / "eval.json").string() + " --plots " + (dir / "plots").string(),
                          dir / "log.txt");
  const std::string log = slurp(dir / "log.txt");
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("Bird's eye view"), std::string::npos) << log;
  EXPECT_NE(log.find("27.27"), std::string::npos) << log;  // Car hard, 11-point: 12 objects
  EXPECT_NE(log.find("n/a"), std::string::npos) << log;    // the sample counts no cyclist

  const auto j = nlohmann::json::parse(slurp(dir / "eval.json"));
  ASSERT_EQ(j.size(), 4u);
  for (const char* m : {"image", "bev", "3d", "aos"})
    for (const char* c : {"car", "pedestrian", "cyclist"})
      for (const char* d : {"easy", "moderate", "hard"}) {
        const auto& e = j.at(m).at(c).at(d);
        EXPECT_TRUE(e.at("n_gt").is_number_integer());
        // An AP where the class has counted ground truth, null (n/a) where it has none.
        const bool has_gt = e.at("n_gt").get<int>() > 0;
        EXPECT_EQ(e.at("AP_11").is_number(), has_gt) << m << " " << c << " " << d;
        EXPECT_EQ(e.at("AP_40").is_number(), has_gt) << m << " " << c << " " << d;
        EXPECT_EQ(e.at("AP_11").is_null(), !has_gt) << m << " " << c << " " << d;
      }
  EXPECT_NEAR(j["3d"]["car"]["moderate"]["AP_11"].get<double>(), 200.0 / 11.0, 1e-9);
  EXPECT_EQ(j["image"]["car"]["hard"]["n_gt"].get<int>(), 12);
  for (const char* m : {"image", "bev", "3d", "aos"})
    for (const char* c : {"car", "pedestrian", "cyclist"}) {
      const fs::path png = dir / "plots" / (std::string(m) + "_" + c + ".png");
      EXPECT_TRUE(fs::exists(png)) << png;
      EXPECT_GT(fs::file_size(png), 1000u) << png;
    }

  // --split: only the listed frames (000003 holds one easy car).
  std::ofstream(dir / "split.txt") << "000003\n";
  ASSERT_EQ(runToLog(VOTE3DEEP_EVAL_APP,
                     "--gt " + labels + " --results " + scored + " --split " +
                         (dir / "split.txt").string() + " --json " + (dir / "split.json").string(),
                     dir / "log_split.txt"),
            0);
  const auto js = nlohmann::json::parse(slurp(dir / "split.json"));
  EXPECT_EQ(js["image"]["car"]["easy"]["n_gt"].get<int>(), 1);
  EXPECT_TRUE(js["image"]["pedestrian"]["easy"]["AP_11"].is_null());

  // --metric bev: only that metric in the JSON.
  ASSERT_EQ(runToLog(VOTE3DEEP_EVAL_APP,
                     "--gt " + labels + " --results " + scored + " --metric bev --json " +
                         (dir / "bev.json").string(),
                     dir / "log2.txt"),
            0);
  const auto jb = nlohmann::json::parse(slurp(dir / "bev.json"));
  EXPECT_EQ(jb.size(), 1u);
  EXPECT_TRUE(jb.contains("bev"));
}

TEST(Vote3DeepEvalApp, RangeBins) {
  // The sample's labels against themselves by range: a table per metric, and in the JSON per
  // bin every object found (recall 1), the bins' ground truth adding up to the whole's.
  const fs::path dir = tempDir("eval_app_range");
  const std::string labels = kSample + "/label_2";
  const std::string scored = scoredLabels(dir);
  ASSERT_EQ(runToLog(VOTE3DEEP_EVAL_APP,
                     "--gt " + labels + " --results " + scored +
                         " --metric bev --range-bins --json " + (dir / "range.json").string(),
                     dir / "log.txt"),
            0)
      << slurp(dir / "log.txt");
  const std::string log = slurp(dir / "log.txt");
  EXPECT_NE(log.find("by range from the sensor"), std::string::npos) << log;
  const auto j = nlohmann::json::parse(slurp(dir / "range.json"));
  ASSERT_TRUE(j.contains("range"));
  int n_gt = 0, bins_with_cars = 0;
  for (const char* bin : {"0-20", "20-40", "40+"}) {
    const auto& hard = j.at("range").at(bin).at("bev").at("car").at("hard");
    n_gt += hard.at("n_gt").get<int>();
    if (hard.at("n_gt").get<int>() > 0) {
      ++bins_with_cars;
      EXPECT_DOUBLE_EQ(hard.at("recall_max").get<double>(), 1.0) << bin;
      EXPECT_DOUBLE_EQ(hard.at("AP_11_recall").get<double>(), 100.0) << bin;
    }
  }
  EXPECT_EQ(n_gt, j["bev"]["car"]["hard"]["n_gt"].get<int>());
  EXPECT_GE(bins_with_cars, 2);
  EXPECT_TRUE(j["range"]["40+"]["range_m"][1].is_null());
  // Without --range-bins the JSON has no "range" key (the 4-metric layout above).
}

TEST(Vote3DeepEvalApp, BootstrapIntervals) {
  // The sample's labels against a results folder that finds the cars of half the frames: the
  // intervals printed and in the JSON, bracketing the AP; the same seed gives the same interval.
  const fs::path dir = tempDir("eval_app_bootstrap");
  const std::string labels = kSample + "/label_2";
  const std::string scored = scoredLabels(dir);
  fs::create_directories(dir / "results");
  int k = 0;
  for (const auto& e : fs::directory_iterator(scored))
    if (k++ % 2 == 0) fs::copy_file(e.path(), dir / "results" / e.path().filename());
  const std::string args = "--gt " + labels + " --results " + (dir / "results").string() +
                           " --metric image --bootstrap 200 --confidence 0.8 --json ";
  ASSERT_EQ(runToLog(VOTE3DEEP_EVAL_APP, args + (dir / "a.json").string(), dir / "log.txt"), 0)
      << slurp(dir / "log.txt");
  EXPECT_NE(slurp(dir / "log.txt").find("80 % bootstrap interval over frames (200 resamples of 8"),
            std::string::npos)
      << slurp(dir / "log.txt");
  ASSERT_EQ(runToLog(VOTE3DEEP_EVAL_APP, args + (dir / "b.json").string(), dir / "log_b.txt"), 0);
  const auto j = nlohmann::json::parse(slurp(dir / "a.json"));
  EXPECT_EQ(j, nlohmann::json::parse(slurp(dir / "b.json")));
  const auto& car = j.at("image").at("car").at("moderate");
  const auto& b = car.at("bootstrap");
  EXPECT_EQ(b.at("resamples").get<int>(), 200);
  EXPECT_NEAR(b.at("confidence").get<double>(), 0.8, 1e-12);
  const double lo = b.at("AP_11_recall")[0], hi = b.at("AP_11_recall")[1];
  const double ap = car.at("AP_11_recall");
  EXPECT_LT(lo, hi);
  EXPECT_LE(lo, ap);
  EXPECT_GE(hi, ap);
  EXPECT_GT(b.at("AP_11_recall_std").get<double>(), 0.0);
  EXPECT_TRUE(j.at("aos").at("car").at("moderate").contains("bootstrap"));
  // --compare: the labels themselves against the half-found results lead in every resample
  // that holds a car the half lacks, never trail.
  ASSERT_EQ(
      runToLog(VOTE3DEEP_EVAL_APP,
               "--gt " + labels + " --results " + scored + " --compare " +
                   (dir / "results").string() + " --metric bev --bootstrap 100 --compare-json " +
                   (dir / "cmp.json").string(),
               dir / "log_cmp.txt"),
      0)
      << slurp(dir / "log_cmp.txt");
  const std::string cmp = slurp(dir / "log_cmp.txt");
  EXPECT_NE(cmp.find("paired-bootstrap interval"), std::string::npos) << cmp;
  const auto car_line = cmp.find("  Car:");
  ASSERT_NE(car_line, std::string::npos) << cmp;
  EXPECT_NE(cmp.find("/ 0 %)", car_line), std::string::npos) << cmp;
  const auto jc = nlohmann::json::parse(slurp(dir / "cmp.json"));
  const auto& cm = jc.at("bev").at("car").at("moderate");
  EXPECT_EQ(cm.at("difference").at("resamples").get<int>(), 100);
  EXPECT_GE(cm.at("a").at("AP_11").get<double>(), cm.at("b").at("AP_11").get<double>());
  EXPECT_EQ(cm.at("share_b_better").get<double>(), 0.0);
  EXPECT_LE(cm.at("difference").at("AP_11")[0].get<double>(),
            cm.at("difference").at("AP_11")[1].get<double>());
  EXPECT_EQ(runToLog(VOTE3DEEP_EVAL_APP, "--gt x --results y --compare-json z.json",
                     dir / "log_cmp3.txt"),
            2);
  EXPECT_NE(runToLog(VOTE3DEEP_EVAL_APP,
                     "--gt " + labels + " --results " + scored + " --compare " +
                         (dir / "nowhere").string(),
                     dir / "log_cmp2.txt"),
            0);
  // Bad settings are usage errors.
  EXPECT_EQ(runToLog(VOTE3DEEP_EVAL_APP, "--gt x --results y --bootstrap -3", dir / "log2.txt"), 2);
  EXPECT_EQ(runToLog(VOTE3DEEP_EVAL_APP, "--gt x --results y --bootstrap 10 --confidence 1",
                     dir / "log3.txt"),
            2);
}

TEST(Vote3DeepEvalApp, ProjectedResults) {
  const fs::path dir = tempDir("eval_app_project");
  const std::string labels = kSample + "/label_2";
  const std::string scored = scoredLabels(dir);
  const int rc =
      runToLog(VOTE3DEEP_EVAL_APP,
               "--gt " + labels + " --results " + scored + " --calib " + kSample +
                   "/calib --project-3d --metric image --json " + (dir / "eval.json").string(),
               dir / "log.txt");
  const std::string log = slurp(dir / "log.txt");
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("discarded"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "eval.json"));
  EXPECT_TRUE(j.contains("image"));
  EXPECT_TRUE(j.contains("aos"));
}

TEST(Vote3DeepEvalApp, BoxErrorsOfTheLabelsThemselves) {
  const fs::path dir = tempDir("eval_app_box_errors");
  const std::string scored = scoredLabels(dir);
  const std::string args =
      scored + " --labels " + kSample + "/label_2 --calib " + kSample + "/calib --metric bev";
  const int rc =
      runToLog(VOTE3DEEP_EVAL_APP, args + " --box-errors Car --box-errors-list", dir / "log.txt");
  const std::string log = slurp(dir / "log.txt");
  ASSERT_EQ(rc, 0) << log;
  // Every labelled car matches itself: IoU 1, no error, none below the overlap.
  const std::size_t at = log.find("| all |");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string row = log.substr(at, log.find('\n', at) - at);
  EXPECT_NE(row.find("1.00 / 1.00 / 1.00"), std::string::npos) << row;
  EXPECT_NE(row.find("+0.00 / +0.00 / +0.00"), std::string::npos) << row;
  EXPECT_NE(log.find("along ray"), std::string::npos);
  EXPECT_NE(log.find("| frame | truth |"), std::string::npos);
  // Usage errors: no calibration, an unknown class, the list alone.
  EXPECT_EQ(
      runToLog(VOTE3DEEP_EVAL_APP, scored + " --labels " + kSample + "/label_2 --box-errors Car",
               dir / "log2.txt"),
      2);
  EXPECT_EQ(runToLog(VOTE3DEEP_EVAL_APP, args + " --box-errors Truck", dir / "log3.txt"), 2);
  EXPECT_EQ(runToLog(VOTE3DEEP_EVAL_APP, args + " --box-errors-list", dir / "log4.txt"), 2);
}

TEST(Vote3DeepEvalApp, BadResultLineFails) {
  const fs::path dir = tempDir("eval_app_bad");
  fs::create_directories(dir / "results");
  std::ofstream(dir / "results" / "000003.txt")
      << "Car 0.00 0 1.55 614.24 181.78 727.31 284.77 1.57 1.73 4.15 1.00 1.75 13.22 1.62 0.9\n"
      << "Car 0.00 0 1.55 614.24 181.78 727.31 284.77 1.57 1.73 4.15 1.00 1.75 13.22 x 0.9\n";
  const int rc = runToLog(VOTE3DEEP_EVAL_APP,
                          "--gt " + kSample + "/label_2 --results " + (dir / "results").string(),
                          dir / "log.txt");
  const std::string log = slurp(dir / "log.txt");
  EXPECT_NE(rc, 0) << log;
  EXPECT_NE(log.find("000003.txt:2"), std::string::npos) << log;
  // A missing ground-truth folder is an error too.
  EXPECT_NE(
      runToLog(VOTE3DEEP_EVAL_APP,
               "--gt " + (dir / "nowhere").string() + " --results " + (dir / "results").string(),
               dir / "log2.txt"),
      0);
  // Usage errors.
  EXPECT_EQ(runToLog(VOTE3DEEP_EVAL_APP, "--gt x --results y --metric foo", dir / "log3.txt"), 2);
}
