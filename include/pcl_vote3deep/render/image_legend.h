// ImageLegend: the key of a picture -- a dark box at the bottom-left corner listing what the
// colours and line styles mean (class colours, ground truth and detection outlines, the sensor).
// The bird's-eye views and the demo's camera image draw one.
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/render/rgb_image.h"

namespace pcl_vote3deep {

struct LegendEntry {
  enum class Style {
    kSwatch,     ///< a filled square: a colour (e.g. a class)
    kThinLine,   ///< a 1-pixel line: e.g. ground-truth outlines
    kThickLine,  ///< a 3-pixel line: e.g. detection outlines
    kOutline,    ///< an empty rectangle: e.g. the sensor's car
  };
  std::string text;
  Rgb colour;
  Style style = Style::kSwatch;
};

/// Draws `entries` top to bottom in a dark, opaque box at the bottom-left corner of `image`
/// (text in the built-in font at `scale`); nothing for no entries.
void drawLegend(RgbImage& image, const std::vector<LegendEntry>& entries, int scale = 1);

}  // namespace pcl_vote3deep
