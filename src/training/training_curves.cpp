#include "pcl_vote3deep/training/training_curves.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace pcl_vote3deep {

namespace {
std::string tick(double v) {
  char buf[32];
  if (std::fabs(v) >= 100 || v == std::floor(v))
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  else if (std::fabs(v) >= 1)
    std::snprintf(buf, sizeof(buf), "%.1f", v);
  else
    std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}
}  // namespace

std::vector<double> axisTicks(double lo, double hi, bool integers) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  if (!integers) {
    for (int i = 0; i <= 5; ++i) ticks.push_back(lo + (hi - lo) * i / 5.0);
    return ticks;
  }
  // A step of 1, 2 or 5 times a power of ten leaving at most 7 intervals: epochs 1..8 tick
  // every epoch, 1..20 every 5, 0..100 every 20.
  const double span = hi - lo;
  double step = 1.0;
  for (double p = 1.0; span / step > 7.0; p *= 10.0)
    for (double m : {1.0, 2.0, 5.0}) {
      step = m * p;
      if (span / step <= 7.0) break;
    }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9; v += step) ticks.push_back(v);
  return ticks;
}

RgbImage drawCurves(const std::vector<CurveSeries>& series, const std::string& title,
                    const std::string& x_label, const std::string& y_label, int width, int height) {
  RgbImage img(width, height);
  // The title on its own line above the y axis' label (8 and 28 px down), the plot below both.
  const int left = 60, right = 20, top = 46, bottom = 70;
  const int pw = width - left - right, ph = height - top - bottom;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = 0.0, y1 = -x0;
  bool integer_x = true;  // epochs: ticks on whole numbers only
  for (const CurveSeries& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      integer_x = integer_x && s.x[i] == std::floor(s.x[i]);
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) {
    x0 = 0;
    x1 = 1;
  }
  if (x1 <= x0) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  y1 += 0.05 * (y1 - y0);
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return top + ph - (y - y0) / (y1 - y0) * ph; };
  const Rgb grid{225, 225, 225}, axis{0, 0, 0};
  for (int i = 0; i <= 5; ++i) {
    const double yv = y0 + (y1 - y0) * i / 5.0;
    img.drawLine(left, py(yv), left + pw, py(yv), grid);
    img.drawText(4, static_cast<int>(py(yv)) - 3, tick(yv), axis);
  }
  for (double xv : axisTicks(x0, x1, integer_x)) {
    img.drawLine(px(xv), top, px(xv), top + ph, grid);
    const std::string xt = tick(xv);
    img.drawText(static_cast<int>(px(xv)) - 3 * static_cast<int>(xt.size()), top + ph + 6, xt,
                 axis);
  }
  img.drawLine(left, top, left, top + ph, axis);
  img.drawLine(left, top + ph, left + pw, top + ph, axis);
  img.drawText(left, 8, title, axis, 1);
  img.drawText(left + pw / 2 - 3 * static_cast<int>(x_label.size()), top + ph + 20, x_label, axis);
  img.drawText(4, top - 18, y_label, axis);
  int lx = left;
  for (const CurveSeries& s : series) {
    bool have = false;
    double qx = 0, qy = 0;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double cx = px(s.x[i]), cy = py(s.y[i]);
      if (have) img.drawLine(qx, qy, cx, cy, s.color, 2);
      img.fillRect(static_cast<int>(cx) - 1, static_cast<int>(cy) - 1, static_cast<int>(cx) + 1,
                   static_cast<int>(cy) + 1, s.color);
      qx = cx;
      qy = cy;
      have = true;
    }
    img.fillRect(lx, height - 24, lx + 14, height - 18, s.color);
    img.drawText(lx + 18, height - 25, s.label, axis);
    lx += 30 + 6 * static_cast<int>(s.label.size());
  }
  return img;
}

}  // namespace pcl_vote3deep
