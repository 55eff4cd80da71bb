#include <gtest/gtest.h>

#include "common/io_test_support.h"
#include "pcl_vote3deep/render/rgb_image.h"

using namespace pcl_vote3deep;

TEST(RgbImage, DrawsAndRoundTripsThroughPng) {
  test::TempDir t;
  RgbImage img(64, 32, {255, 255, 255});
  img.drawLine(0, 0, 63, 31, {255, 0, 0});
  img.fillRect(10, 10, 12, 12, {0, 0, 255});
  img.drawText(30, 2, "AP 1", {0, 0, 0});
  img.drawLine(-1e9, 5, 1e9, 5, {0, 255, 0});  // huge coordinates are clipped cheaply
  EXPECT_EQ(img.pixel(0, 0).r, 255);
  EXPECT_EQ(img.pixel(0, 0).g, 0);
  EXPECT_EQ(img.pixel(11, 11).b, 255);
  EXPECT_EQ(img.pixel(40, 5).g, 255);
  img.savePng(t.file("a.png"));
  const RgbImage back = RgbImage::loadPng(t.file("a.png"));
  ASSERT_EQ(back.width(), 64);
  ASSERT_EQ(back.height(), 32);
  EXPECT_EQ(back.data(), img.data());
  EXPECT_THROW(img.savePng(t.file("no/dir/a.png")), std::runtime_error);
  test::writeText(t.file("bad.png"), "not a png");
  EXPECT_THROW(RgbImage::loadPng(t.file("bad.png")), std::runtime_error);
  EXPECT_THROW(RgbImage(0, 5), std::invalid_argument);
}
