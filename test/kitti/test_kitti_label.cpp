#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/io_test_support.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::TempDir;

TEST(KittiLabel, ParsesAllFieldsTyped) {
  const KittiObject o = parseKittiLabelLine(
      "Pedestrian 0.00 0 -0.20 712.40 143.00 810.73 307.92 1.89 0.48 1.20 1.84 1.47 8.41 0.01");
  EXPECT_EQ(o.type, "Pedestrian");
  EXPECT_FLOAT_EQ(o.truncation, 0.0f);
  EXPECT_EQ(o.occlusion, 0);
  EXPECT_FLOAT_EQ(o.alpha, -0.20f);
  EXPECT_FLOAT_EQ(o.bbox[0], 712.40f);
  EXPECT_FLOAT_EQ(o.bbox[3], 307.92f);
  EXPECT_FLOAT_EQ(o.height, 1.89f);
  EXPECT_FLOAT_EQ(o.width, 0.48f);
  EXPECT_FLOAT_EQ(o.length, 1.20f);
  EXPECT_FLOAT_EQ(o.location.z(), 8.41f);
  EXPECT_FLOAT_EQ(o.rotation_y, 0.01f);
  EXPECT_FALSE(o.has_score);
  const KittiObject r =
      parseKittiLabelLine("Car -1 -1 -10 0 0 100 50 1.5 1.6 3.9 1 1.7 20 0.5 0.875");
  EXPECT_TRUE(r.has_score);
  EXPECT_FLOAT_EQ(r.score, 0.875f);
  EXPECT_EQ(r.occlusion, -1);
}

TEST(KittiLabel, RoundTripOfEverySampleFile) {
  TempDir t;
  int objects = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::sampleDir() + "/label_2")) {
    const auto a = readKittiLabels(e.path().string());
    writeKittiLabels(t.file("l.txt"), a);
    const auto b = readKittiLabels(t.file("l.txt"));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].type, b[i].type);
      EXPECT_EQ(a[i].occlusion, b[i].occlusion);
      EXPECT_NEAR(a[i].bbox[2], b[i].bbox[2], 1e-4);
      EXPECT_NEAR(a[i].location.z(), b[i].location.z(), 1e-4);
      EXPECT_NEAR(a[i].rotation_y, b[i].rotation_y, 1e-4);
      ++objects;
    }
  }
  EXPECT_EQ(objects, 19 + 4 + 2 + 1 + 1 + 1 + 21);  // counts from the sample's README
}

TEST(KittiLabel, ResultsWithScoreRoundTrip) {
  TempDir t;
  KittiObject o;
  o.type = "Cyclist";
  o.bbox = {10, 20, 30, 60};
  o.height = 1.7f;
  o.width = 0.6f;
  o.length = 1.8f;
  o.location = {2, 1.6f, 15};
  o.rotation_y = -1.2f;
  o.score = 3.25f;
  o.has_score = true;
  writeKittiLabels(t.file("r.txt"), {o, o});
  const auto back = readKittiLabels(t.file("r.txt"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[1].has_score);
  EXPECT_FLOAT_EQ(back[1].score, 3.25f);
  EXPECT_EQ(formatKittiLabelLine(back[0]), formatKittiLabelLine(o));
}

TEST(KittiLabel, BadLinesNameFileAndLine) {
  TempDir t;
  const std::string good =
      "Car 0.00 0 1.85 387.63 181.54 423.81 203.12 1.67 1.87 3.69 -16.53 2.39 58.49 1.57";
  test::writeText(t.file("few.txt"), good + "\n\nCar 0 0 1 2 3\n");
  test::expectIoError([&] { readKittiLabels(t.file("few.txt")); },
                      {"few.txt:3", "15 fields", "found 6"});
  test::writeText(
      t.file("nan.txt"),
      "Car 0.00 0 1.85 387.63 abc 423.81 203.12 1.67 1.87 3.69 -16.53 2.39 58.49 1.57\n");
  test::expectIoError([&] { readKittiLabels(t.file("nan.txt")); },
                      {"nan.txt:1", "bbox_top", "abc"});
  test::writeText(t.file("inf.txt"),
                  "Car 0.00 0 1.85 387.63 1 423.81 203.12 1.67 1.87 3.69 -16.53 inf 58.49 1.57\n");
  test::expectIoError([&] { readKittiLabels(t.file("inf.txt")); }, {"inf.txt:1", "location_y"});
  test::writeText(t.file("occ.txt"),
                  "Car 0.00 0.5 1.85 387.63 1 423.81 203.12 1.67 1.87 3.69 -16.53 1 58.49 1.57\n");
  test::expectIoError([&] { readKittiLabels(t.file("occ.txt")); }, {"occ.txt:1", "occluded"});
  test::writeText(t.file("long.txt"), good + " 0.5 7\n");
  test::expectIoError([&] { readKittiLabels(t.file("long.txt")); }, {"long.txt:1", "found 17"});
  test::expectIoError([&] { readKittiLabels(t.file("missing.txt")); },
                      {"missing.txt", "cannot be opened"});
}

TEST(KittiLabel, EmptyFileHasNoObjects) {
  TempDir t;
  test::writeText(t.file("e.txt"), "\n  \n");
  EXPECT_TRUE(readKittiLabels(t.file("e.txt")).empty());
}
