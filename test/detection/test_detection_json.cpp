// Detections as JSON: the round trip keeps every field exactly, numbers are written short, and a
// file that is not a detections file is refused naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/dirs_test_support.h"
#include "pcl_vote3deep/detection/detection_json.h"

using namespace pcl_vote3deep;

namespace {

Detection detection(const std::string& cls, float score, float x, float y, float yaw, int bin) {
  Detection d;
  d.class_name = cls;
  d.score = score;
  d.box.bottom_center = Eigen::Vector3f(x, y, -1.73f);
  d.box.length = 3.9f;
  d.box.width = 1.6f;
  d.box.height = 1.5f;
  d.box.yaw = yaw;
  d.orientation_bin = bin;
  return d;
}

void expectSame(const Detection& a, const Detection& b) {
  EXPECT_EQ(a.class_name, b.class_name);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.orientation_bin, b.orientation_bin);
  EXPECT_EQ(a.box.bottom_center, b.box.bottom_center);
  EXPECT_EQ(a.box.length, b.box.length);
  EXPECT_EQ(a.box.width, b.box.width);
  EXPECT_EQ(a.box.height, b.box.height);
  EXPECT_EQ(a.box.yaw, b.box.yaw);
}

}  // namespace

TEST(DetectionJson, RoundTripKeepsEveryFieldExactly) {
  DetectionFrame f;
  f.frame = "000042";
  f.detections = {detection("Car", 1.52f, 12.1f, -3.4f, 1.5707964f, 1),
                  detection("Pedestrian", -0.1234567f, 0.3333333f, 7.0f, -3.1f, 0)};
  const DetectionFrame back = detectionFrameFromJson(detectionFrameToJson(f), "<test>");
  EXPECT_EQ(back.frame, "000042");
  ASSERT_EQ(back.detections.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) expectSame(back.detections[i], f.detections[i]);
}

TEST(DetectionJson, WritesShortNumbersAndNamesTheAxes) {
  const std::string text =
      detectionFrameToJson(DetectionFrame{"7", {detection("Car", 1.52f, 12.1f, -3.4f, 0.25f, 0)}});
  EXPECT_NE(text.find("1.52"), std::string::npos) << text;
  EXPECT_EQ(text.find("1.519999"), std::string::npos) << text;
  EXPECT_NE(text.find("\"class_name\": \"Car\""), std::string::npos) << text;
  EXPECT_NE(text.find(kDetectionJsonAxes), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(DetectionJson, EmptyFrameIsAFrameWithoutDetections) {
  const DetectionFrame back =
      detectionFrameFromJson(detectionFrameToJson(DetectionFrame{"1", {}}), "<test>");
  EXPECT_TRUE(back.detections.empty());
}

TEST(DetectionJson, FileRoundTripAndRefusals) {
  const auto dir = test::freshTestDir("detection_json");
  const std::string path = (dir / "000001.json").string();
  writeDetectionFrame(path, DetectionFrame{"000001", {detection("Cyclist", 0.5f, 5, 5, 0, 0)}});
  EXPECT_EQ(readDetectionFrame(path).detections.at(0).class_name, "Cyclist");

  const auto refused = [&](const std::string& text, const std::string& why) {
    try {
      detectionFrameFromJson(text, "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const IoError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused("{\"frame\": \"1\", \"detections\": [", "not a detections file");
  refused("[1, 2]", "one JSON object");
  refused("{\"frame\": \"1\", \"detections\": [{\"class_name\": \"Car\", \"score\": 1}]}", "box");
  refused("{\"frame\": \"1\", \"axes\": \"camera\", \"detections\": []}", "axes");
  refused(
      "{\"frame\": \"1\", \"detections\": [{\"class_name\": \"Car\", \"score\": 1, "
      "\"orientation_bin\": 0, \"box\": {\"bottom_center\": [1, 2], \"length\": 1, \"width\": 1, "
      "\"height\": 1, \"yaw\": 0}}]}",
      "3 numbers");
  EXPECT_THROW(readDetectionFrame((dir / "missing.json").string()), IoError);
}
