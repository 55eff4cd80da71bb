// RgbImage: a plain 8-bit RGB raster with the few drawing primitives the project's plots and
// bird's-eye views need, written to PNG through libpng.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_vote3deep {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class RgbImage {
 public:
  RgbImage(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& data() const { return data_; }

  Rgb pixel(int x, int y) const;
  /// Sets a pixel; coordinates outside the image are ignored.
  void setPixel(int x, int y, Rgb c);
  /// Alpha-blends c over the pixel (alpha in [0, 1]).
  void blendPixel(int x, int y, Rgb c, float alpha);
  /// Line from (x0, y0) to (x1, y1), clipped to the image, `thickness` pixels wide.
  void drawLine(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);
  /// Text in a built-in 5x7 pixel font (ASCII 32-126), scaled by `scale`.
  void drawText(int x, int y, const std::string& text, Rgb c, int scale = 1);

  /// Writes a PNG; throws std::runtime_error naming the file on failure.
  void savePng(const std::string& path) const;
  /// Reads an 8-bit RGB or RGBA PNG (for tests and overlays); throws naming the file.
  static RgbImage loadPng(const std::string& path);

 private:
  int width_, height_;
  std::vector<std::uint8_t> data_;
};

}  // namespace pcl_vote3deep
