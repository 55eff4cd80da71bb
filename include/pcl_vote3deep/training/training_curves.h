// Training curves as PNG charts: loss (total, hinge, L1) and validation AP per epoch, drawn with
// the render module's RgbImage.
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/render/rgb_image.h"

namespace pcl_vote3deep {

/// One curve over epochs.
struct CurveSeries {
  std::string label;
  std::vector<double> x, y;  ///< x: epochs; points with non-finite y are skipped
  Rgb color{0, 0, 0};
};

/// Tick positions of an axis from lo to hi: six evenly spaced values, or with `integers` whole
/// numbers only (a step of 1, 2 or 5 times a power of ten, at most 7 intervals), as drawCurves uses
/// for x values that are all whole (epochs).
std::vector<double> axisTicks(double lo, double hi, bool integers);

/// A line chart: axes fitted to the data (y from min(0, min y) to max y), grid, tick labels,
/// a title and a legend.  Throws std::runtime_error if the PNG cannot be written.
RgbImage drawCurves(const std::vector<CurveSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, int width = 640,
                    int height = 420);

}  // namespace pcl_vote3deep
