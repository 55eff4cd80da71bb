// Precision-recall charts (see pr_curve_plot.h).
#include "pcl_vote3deep/render/pr_curve_plot.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace pcl_vote3deep {

Rgb prCurveColor(int difficulty_index) {
  switch (difficulty_index) {
    case 0:
      return {214, 39, 40};  // easy: red
    case 1:
      return {44, 160, 44};  // moderate: green
    case 2:
      return {31, 119, 180};  // hard: blue
    default:
      return {80, 80, 80};
  }
}

namespace {

constexpr int kGlyphAdvance = 6;  // 5x7 font, one column of spacing
constexpr int kGlyphHeight = 7;

int textWidth(const std::string& s, int scale) {
  return static_cast<int>(s.size()) * kGlyphAdvance * scale - scale;
}

}  // namespace

RgbImage renderPrCurvePlot(const std::vector<PlotSeries>& series,
                           const PrCurvePlotOptions& options) {
  if (options.width < 200 || options.height < 150)
    throw std::invalid_argument("renderPrCurvePlot: plot must be at least 200 x 150 pixels");
  for (const auto& s : series)
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("renderPrCurvePlot: series '" + s.label +
                                  "' has x and y of different lengths");

  const Rgb black{0, 0, 0}, grid{220, 220, 220}, grey{90, 90, 90};
  RgbImage img(options.width, options.height, Rgb{255, 255, 255});
  const int text_scale = options.width >= 480 ? 2 : 1;
  const int th = kGlyphHeight * text_scale;

  // Plot area.
  const int left = 14 + th + textWidth("0.0", text_scale) + 10;
  const int right = options.width - 16;
  const int top = 12 + (options.title.empty() ? 0 : th + 10);
  const int legend_h = static_cast<int>(series.size()) * (th + 6) + (series.empty() ? 0 : 10);
  const int bottom = options.height - (14 + 2 * th + 10 + th / 2) - legend_h;
  const double pw = right - left, ph = bottom - top;
  auto px = [&](double x) { return left + std::clamp(x, 0.0, 1.0) * pw; };
  auto py = [&](double y) { return bottom - std::clamp(y, 0.0, 1.0) * ph; };

  // Grid and tick labels every 0.1 (labels every 0.2).
  for (int k = 0; k <= 10; ++k) {
    const double v = k / 10.0;
    img.drawLine(px(v), top, px(v), bottom, grid);
    img.drawLine(left, py(v), right, py(v), grid);
    if (k % 2 == 0) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "%.1f", v);
      const std::string lab(buf);
      img.drawText(static_cast<int>(px(v)) - textWidth(lab, text_scale) / 2, bottom + 6, lab, grey,
                   text_scale);
      img.drawText(left - 6 - textWidth(lab, text_scale), static_cast<int>(py(v)) - th / 2, lab,
                   grey, text_scale);
    }
  }
  // Frame.
  img.drawLine(left, top, right, top, black);
  img.drawLine(left, bottom, right, bottom, black);
  img.drawLine(left, top, left, bottom, black);
  img.drawLine(right, top, right, bottom, black);

  // Title and axis labels (the y label is written letter by letter downwards).
  if (!options.title.empty())
    img.drawText((options.width - textWidth(options.title, text_scale)) / 2, 10, options.title,
                 black, text_scale);
  img.drawText(left + (right - left - textWidth(options.x_label, text_scale)) / 2,
               bottom + 8 + th / 2 + th + 8, options.x_label, black, text_scale);
  {
    const int n = static_cast<int>(options.y_label.size());
    const int step = th + text_scale;
    int y = top + (bottom - top - n * step) / 2;
    for (char ch : options.y_label) {
      img.drawText(6, y, std::string(1, ch), black, text_scale);
      y += step;
    }
  }

  // Curves.
  for (const auto& s : series) {
    if (s.x.size() == 1)
      img.fillRect(static_cast<int>(px(s.x[0])) - 2, static_cast<int>(py(s.y[0])) - 2,
                   static_cast<int>(px(s.x[0])) + 2, static_cast<int>(py(s.y[0])) + 2, s.color);
    for (std::size_t i = 1; i < s.x.size(); ++i)
      img.drawLine(px(s.x[i - 1]), py(s.y[i - 1]), px(s.x[i]), py(s.y[i]), s.color,
                   options.line_thickness);
  }

  // Legend below the axes, one line per series.
  int ly = options.height - legend_h + 6;
  const int lx = left;
  for (const auto& s : series) {
    img.fillRect(lx, ly + th / 2 - 1, lx + 18, ly + th / 2 + 1, s.color);
    img.drawText(lx + 24, ly, s.label, black, text_scale);
    ly += th + 6;
  }
  return img;
}

void savePrCurvePlot(const std::string& path, const std::vector<PlotSeries>& series,
                     const PrCurvePlotOptions& options) {
  renderPrCurvePlot(series, options).savePng(path);
}

}  // namespace pcl_vote3deep
