// Reports (table, JSON, PR curve files), label folder loading, detection projection and the
// PR plot renderer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/dirs_test_support.h"
#include "common/evaluation_test_support.h"
#include "pcl_vote3deep/evaluation/box_overlap.h"
#include "pcl_vote3deep/evaluation/detection_projection.h"
#include "pcl_vote3deep/evaluation/evaluation_report.h"
#include "pcl_vote3deep/evaluation/label_frames.h"
#include "pcl_vote3deep/render/pr_curve_plot.h"

using namespace pcl_vote3deep;
using namespace pcl_vote3deep::test;
namespace fs = std::filesystem;

namespace {

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

fs::path tempDir(const std::string& name) { return pcl_vote3deep::test::freshTestDir(name); }

}  // namespace

TEST(EvaluationReport, JsonStructureAndNulls) {
  std::vector<FrameLabels> gt = makeFrames(2), res = makeFrames(2);
  gt[0].objects.push_back(easyCar());
  res[0].objects.push_back(withScore(easyCar(), 0.8f));
  KittiEvaluator ev;
  const auto r = ev.evaluate(gt, res);
  const auto j = nlohmann::json::parse(kittiResultToJson(r));
  for (const char* m : {"image", "bev", "3d", "aos"}) {
    ASSERT_TRUE(j.contains(m)) << m;
    for (const char* c : {"car", "pedestrian", "cyclist"})
      for (const char* d : {"easy", "moderate", "hard"}) {
        const auto& e = j[m][c][d];
        ASSERT_TRUE(e.contains("AP_11") && e.contains("AP_40") && e.contains("n_gt") &&
                    e.contains("AP_11_recall") && e.contains("AP_40_recall") &&
                    e.contains("P_at_R50") && e.contains("P_at_R80"));
        EXPECT_EQ(e.size(), 7u);
      }
    EXPECT_NEAR(j[m]["car"]["easy"]["AP_11"].get<double>(), 100.0 / 11.0, 1e-9);
    EXPECT_NEAR(j[m]["car"]["easy"]["AP_11_recall"].get<double>(), 100.0, 1e-9);
    EXPECT_EQ(j[m]["car"]["easy"]["n_gt"].get<int>(), 1);
    EXPECT_NEAR(j[m]["car"]["easy"]["P_at_R80"].get<double>(), 100.0, 1e-9);
    EXPECT_TRUE(j[m]["cyclist"]["easy"]["P_at_R50"].is_null());
    EXPECT_TRUE(j[m]["cyclist"]["easy"]["AP_11"].is_null());
    EXPECT_TRUE(j[m]["pedestrian"]["hard"]["AP_40"].is_null());
  }
  const std::string table = formatKittiResultTable(r, KittiMetric::kBev);
  EXPECT_NE(table.find("Car"), std::string::npos);
  EXPECT_NE(table.find("9.09"), std::string::npos);
  EXPECT_NE(table.find("Cyclist"), std::string::npos);
  const std::string by_recall = formatKittiResultTable(r, KittiMetric::kBev, true);
  EXPECT_NE(by_recall.find("actual recall"), std::string::npos);
  EXPECT_NE(by_recall.find("100.00"), std::string::npos);
  const std::string at_recall = formatKittiPrecisionAtRecallTable(r, KittiMetric::kBev);
  EXPECT_NE(at_recall.find("80 % recall"), std::string::npos);
  EXPECT_NE(at_recall.find("Car         |   100.00   100.00 |"), std::string::npos) << at_recall;
  EXPECT_NE(at_recall.find("Cyclist     |        -        - |"), std::string::npos) << at_recall;
}

// A class with detections but no ground truth has no AP: n/a in the table, null in the JSON
// (the benchmark's arithmetic gives 0, which reads as a measured failure).
TEST(EvaluationReport, NoGroundTruthIsNotApplicable) {
  std::vector<FrameLabels> gt = makeFrames(1), res = makeFrames(1);
  gt[0].objects.push_back(easyCar());
  res[0].objects.push_back(withScore(easyCar(), 0.8f));
  KittiObject ped = withScore(easyCar(700.0f, 5.0f), 0.5f);
  ped.type = "Pedestrian";
  res[0].objects.push_back(ped);
  const auto r = KittiEvaluator().evaluate(gt, res);
  const KittiApResult& p =
      r.get(KittiMetric::kBev, KittiClass::kPedestrian, KittiDifficulty::kModerate);
  ASSERT_TRUE(p.valid);  // the evaluator counts the detection ...
  ASSERT_EQ(p.n_gt, 0);  // ... against no ground truth
  const auto j = nlohmann::json::parse(kittiResultToJson(r));
  EXPECT_TRUE(j["bev"]["pedestrian"]["moderate"]["AP_11"].is_null());
  EXPECT_TRUE(j["bev"]["pedestrian"]["moderate"]["AP_40_recall"].is_null());
  EXPECT_FALSE(j["bev"]["car"]["easy"]["AP_11"].is_null());
  const std::string table = formatKittiResultTable(r, KittiMetric::kBev);
  const std::size_t row = table.find("Pedestrian");
  ASSERT_NE(row, std::string::npos);
  const std::string ped_row = table.substr(row, table.find('\n', row) - row);
  EXPECT_NE(ped_row.find("n/a"), std::string::npos) << ped_row;
  EXPECT_EQ(ped_row.find("0.00"), std::string::npos) << ped_row;
}

TEST(EvaluationReport, PrCurveFilesAndPlots) {
  std::vector<FrameLabels> gt = makeFrames(5), res = makeFrames(5);
  for (int i = 0; i < 5; ++i) {
    gt[i].objects.push_back(easyCar());
    res[i].objects.push_back(withScore(easyCar(), 0.1f * i));
    res[i].objects.push_back(withScore(easyCar(900, 12), 0.05f + 0.1f * i));  // false positives
  }
  KittiEvaluator::Options opt;
  opt.bev = opt.box3d = false;
  const auto r = KittiEvaluator(opt).evaluate(gt, res);
  const fs::path dir = tempDir("pr_curves");
  const auto files = saveKittiPrCurves(r, dir.string());
  EXPECT_EQ(files.size(), 2u * 2u * 3u);  // image + aos, 3 classes, png + csv
  for (const auto& f : files) EXPECT_TRUE(fs::exists(f)) << f;
  const RgbImage img = RgbImage::loadPng((dir / "image_car.png").string());
  EXPECT_EQ(img.width(), PrCurvePlotOptions().width);
  // The easy curve is drawn in its colour somewhere.
  const Rgb easy = prCurveColor(0);
  int coloured = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const Rgb p = img.pixel(x, y);
      coloured += p.r == easy.r && p.g == easy.g && p.b == easy.b;
    }
  EXPECT_GT(coloured, 50);
  std::ifstream csv(dir / "image_car.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("difficulty,index,score_threshold,recall", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3 * 5);  // 5 thresholds per difficulty
}

TEST(PrCurvePlot, RejectsBadInput) {
  PlotSeries s;
  s.x = {0, 1};
  s.y = {1};
  EXPECT_THROW(renderPrCurvePlot({s}), std::invalid_argument);
  PrCurvePlotOptions tiny;
  tiny.width = 50;
  EXPECT_THROW(renderPrCurvePlot({}, tiny), std::invalid_argument);
}

TEST(LabelFrames, LoadsSampleAndReportsBadLines) {
  const auto ids = listLabelIds(kSample + "/label_2");
  ASSERT_EQ(ids.size(), 8u);
  EXPECT_EQ(ids.front(), "000000");
  const auto frames = loadLabelFrames(kSample + "/label_2", ids, MissingLabelFile::kError);
  EXPECT_EQ(frames[1].objects.size(), 7u);

  const fs::path dir = tempDir("label_frames");
  std::ofstream(dir / "000001.txt") << "Car 0.00 0 1.85 387.63 181.54 423.81 203.12 1.67 1.87 "
                                       "3.69 -16.53 2.39 58.49 1.57 0.9\n"
                                    << "Car 0.00 0 x 1 2 3 4 5 6 7 8 9 10 11 0.5\n";
  try {
    loadLabelFrames(dir.string(), {"000001"}, MissingLabelFile::kEmpty);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("000001.txt"), std::string::npos);
  }
  // Missing result files are empty frames; missing ground truth is an error.
  const auto empty = loadLabelFrames(dir.string(), {"000007"}, MissingLabelFile::kEmpty);
  ASSERT_EQ(empty.size(), 1u);
  EXPECT_TRUE(empty[0].objects.empty());
  EXPECT_THROW(loadLabelFrames(dir.string(), {"000007"}, MissingLabelFile::kError), IoError);

  std::ofstream(dir / "split.txt") << "000003\n\n  000001 \n";
  EXPECT_EQ(readIdList((dir / "split.txt").string()),
            (std::vector<std::string>{"000003", "000001"}));
  std::ofstream(dir / "bad_split.txt") << "000003 000004\n";
  EXPECT_THROW(readIdList((dir / "bad_split.txt").string()), IoError);
}

TEST(DetectionProjection, ReproducesGroundTruthBoxesAndDropsOutsiders) {
  // The 3D boxes of fully visible sample cars project close to their labelled 2D boxes.
  const auto calib = KittiCalibration::load(kSample + "/calib/000003.txt");
  auto objects = readKittiLabels(kSample + "/label_2/000003.txt");
  std::vector<KittiObject> dets;
  for (const auto& o : objects)
    if (o.type == "Car") dets.push_back(o);
  const KittiObject car = dets.front();
  KittiObject behind = car;
  behind.location.z() = -10.0f;  // behind the camera
  KittiObject aside = car;
  aside.location.x() = 200.0f;  // far outside the image
  KittiObject no_alpha = car;
  no_alpha.alpha = -10.0f;
  dets = {car, behind, aside, no_alpha};
  const auto size = readPngImageSize(kSample + "/image_2/000003.png");
  ASSERT_TRUE(size);
  EXPECT_EQ(size->first, 1242);
  EXPECT_EQ(size->second, 375);
  const ProjectionStats st = projectDetectionsToImage(dets, calib, size->first, size->second);
  EXPECT_EQ(st.kept, 2u);
  EXPECT_EQ(st.discarded, 2u);
  ASSERT_EQ(dets.size(), 2u);
  const double iou = imageBoxOverlap(imageBoxOf(dets[0]), imageBoxOf(car));
  EXPECT_GT(iou, 0.9);
  EXPECT_NEAR(dets[1].alpha, car.alpha, 0.02);  // recomputed from the 3D box
  EXPECT_FALSE(readPngImageSize(kSample + "/label_2/000003.txt"));
}
