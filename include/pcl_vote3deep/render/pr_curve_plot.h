// PrCurvePlot: precision-recall (or orientation-similarity-recall) curves drawn as a PNG chart
// like the paper's Fig. 5 and KITTI's own plots -- unit axes with a grid, one coloured curve per
// series (Easy / Moderate / Hard), a title and a legend below the axes.
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/render/rgb_image.h"

namespace pcl_vote3deep {

/// One curve: points (x[i], y[i]) joined in order; both in [0, 1] (values outside are clamped).
struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  Rgb color{0, 0, 0};
};

struct PrCurvePlotOptions {
  int width = 640;
  int height = 520;
  std::string title;
  std::string x_label = "Recall";
  std::string y_label = "Precision";
  int line_thickness = 2;
};

/// KITTI's plot colours for Easy, Moderate and Hard.
Rgb prCurveColor(int difficulty_index);

/// Draws the chart.  Throws std::invalid_argument for a series with x/y of different lengths
/// or a size under 200 x 150 pixels.
RgbImage renderPrCurvePlot(const std::vector<PlotSeries>& series,
                           const PrCurvePlotOptions& options = PrCurvePlotOptions());

/// Draws the chart and writes it as a PNG (RgbImage::savePng errors propagate).
void savePrCurvePlot(const std::string& path, const std::vector<PlotSeries>& series,
                     const PrCurvePlotOptions& options = PrCurvePlotOptions());

}  // namespace pcl_vote3deep
