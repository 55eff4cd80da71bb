// BirdEyeView: top-down rendering of velodyne clouds and KITTI boxes (see the header).
#include "pcl_vote3deep/render/bird_eye_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/kitti_box.h"

namespace pcl_vote3deep {

int BirdEyeView::imageWidth() const {
  return std::max(
      1, static_cast<int>(std::lround((options_.y_max - options_.y_min) / options_.resolution)));
}

int BirdEyeView::imageHeight() const {
  return std::max(
      1, static_cast<int>(std::lround((options_.x_max - options_.x_min) / options_.resolution)));
}

void BirdEyeView::toPixel(double x, double y, double& col, double& row) const {
  // Forward (+x) is up, left (+y) is left.
  col = (options_.y_max - y) / options_.resolution;
  row = (options_.x_max - x) / options_.resolution;
}

Rgb BirdEyeView::colourMap(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // Piecewise-linear dark blue -> blue -> cyan -> pale -> white: no greens, reds or yellows,
  // which are left to the label boxes.
  static const double stops[5][3] = {
      {35, 45, 95}, {40, 100, 220}, {0, 200, 245}, {160, 240, 255}, {255, 255, 255}};
  const double s = t * 4.0;
  const int i = std::min(3, static_cast<int>(s));
  const double f = s - i;
  Rgb c;
  c.r = static_cast<std::uint8_t>(stops[i][0] + f * (stops[i + 1][0] - stops[i][0]));
  c.g = static_cast<std::uint8_t>(stops[i][1] + f * (stops[i + 1][1] - stops[i][1]));
  c.b = static_cast<std::uint8_t>(stops[i][2] + f * (stops[i + 1][2] - stops[i][2]));
  return c;
}

Rgb BirdEyeView::labelColour(const std::string& type) {
  if (type == "Car") return {60, 255, 60};
  if (type == "Pedestrian" || type == "Person_sitting") return {255, 60, 60};
  if (type == "Cyclist") return {255, 230, 40};
  if (type == "Van" || type == "Truck" || type == "Tram") return {60, 220, 255};
  if (type == "DontCare") return {128, 128, 128};
  return {255, 120, 255};  // Misc and anything else
}

void BirdEyeView::drawRangeRings(RgbImage& image) const {
  if (options_.range_ring_step <= 0) return;
  const Rgb ring{70, 70, 70};
  const double max_r = std::max(
      {std::hypot(options_.x_min, options_.y_min), std::hypot(options_.x_min, options_.y_max),
       std::hypot(options_.x_max, options_.y_min), std::hypot(options_.x_max, options_.y_max)});
  for (double r = options_.range_ring_step; r <= max_r; r += options_.range_ring_step) {
    const int segments = std::max(64, static_cast<int>(r * 8));
    for (int k = 0; k < segments; ++k) {
      const double a0 = kTwoPi * k / segments, a1 = kTwoPi * (k + 1) / segments;
      double c0, r0, c1, r1;
      toPixel(r * std::cos(a0), r * std::sin(a0), c0, r0);
      toPixel(r * std::cos(a1), r * std::sin(a1), c1, r1);
      image.drawLine(c0, r0, c1, r1, ring, 1);
    }
  }
}

void BirdEyeView::drawCloud(RgbImage& image, const pcl::PointCloud<pcl::PointXYZI>& cloud) const {
  // Draw from low to high so that objects stand out over the ground.
  std::vector<int> order(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return cloud[a].z < cloud[b].z; });
  const double zr = std::max(1e-6, options_.z_max - options_.z_min);
  for (int i : order) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    double col, row;
    toPixel(p.x, p.y, col, row);
    const int c = static_cast<int>(std::floor(col)), r = static_cast<int>(std::floor(row));
    if (c < 0 || r < 0 || c >= image.width() || r >= image.height()) continue;
    double t;
    if (options_.colour == BevColourMode::Height)
      t = (p.z - options_.z_min) / zr;
    else  // KITTI reflectance is mostly below 0.5: stretch with a square root
      t = std::sqrt(std::clamp(static_cast<double>(p.intensity), 0.0, 1.0));
    image.blendPixel(c, r, colourMap(t), options_.point_alpha);
  }
}

std::vector<BevBox> BirdEyeView::boxesFromLabels(const std::vector<KittiObject>& labels,
                                                 const KittiCalibration& calib) const {
  std::vector<BevBox> out;
  for (const auto& label : labels) {
    const bool dont_care = label.isDontCare();
    if (dont_care && !options_.draw_dont_care) continue;
    if (label.length <= 0 || label.width <= 0 || std::abs(label.location.z()) > 500) continue;
    out.push_back(BevBox{sensorBoxFromLabel(label, calib), label.type, !label.has_score});
  }
  return out;
}

void BirdEyeView::drawLabels(RgbImage& image, const std::vector<KittiObject>& labels,
                             const KittiCalibration& calib) const {
  for (const BevBox& b : boxesFromLabels(labels, calib))
    drawBox(image, b.box, labelColour(b.class_name), b.ground_truth ? 1 : options_.box_thickness);
}

void BirdEyeView::drawBox(RgbImage& image, const OrientedBox& box, Rgb colour,
                          int thickness) const {
  const auto f = box.footprint().corners();
  double px[4], py[4];
  for (int k = 0; k < 4; ++k) toPixel(f[k].x(), f[k].y(), px[k], py[k]);
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    image.drawLine(px[k], py[k], px[j], py[j], colour, thickness);
  }
  // Heading: a line from the box centre to the middle of the front face (corners 0 and 3 are
  // the front ones, OrientedBox::corners' order).
  const double cx = 0.25 * (px[0] + px[1] + px[2] + px[3]);
  const double cy = 0.25 * (py[0] + py[1] + py[2] + py[3]);
  image.drawLine(cx, cy, 0.5 * (px[0] + px[3]), 0.5 * (py[0] + py[3]), colour,
                 std::max(1, thickness - 1));
}

void BirdEyeView::drawSensor(RgbImage& image) const {
  double c, r;
  toPixel(0, 0, c, r);
  // The recording car (KITTI's VW Passat, ~4.6 x 1.8 m, sensor ~0.3 m behind its centre).
  double fl_c, fl_r, rr_c, rr_r;
  toPixel(2.6, 0.9, fl_c, fl_r);
  toPixel(-2.0, -0.9, rr_c, rr_r);
  const Rgb colour = options_.sensor_colour;
  image.drawLine(fl_c, fl_r, rr_c, fl_r, colour, 1);
  image.drawLine(rr_c, fl_r, rr_c, rr_r, colour, 1);
  image.drawLine(rr_c, rr_r, fl_c, rr_r, colour, 1);
  image.drawLine(fl_c, rr_r, fl_c, fl_r, colour, 1);
  image.fillRect(static_cast<int>(c) - 1, static_cast<int>(r) - 1, static_cast<int>(c) + 1,
                 static_cast<int>(r) + 1, colour);
}

int BirdEyeView::textScale() const { return std::max(1, imageWidth() / 400); }

void BirdEyeView::drawScale(RgbImage& image) const {
  const double width_m = imageWidth() * options_.resolution;
  double length = 1.0;
  for (const double l : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (l <= width_m / 5.0) length = l;
  const int scale = textScale();
  const int bar = static_cast<int>(std::lround(length / options_.resolution));
  const int margin = 6 * scale;
  const int x1 = image.width() - 1 - margin, x0 = x1 - bar;
  const int y = image.height() - 1 - margin;
  const Rgb white{235, 235, 235};
  char text[64];
  if (options_.range_ring_step > 0)
    std::snprintf(text, sizeof(text), "%g m (rings %g m)", length, options_.range_ring_step);
  else
    std::snprintf(text, sizeof(text), "%g m", length);
  const int text_w = 6 * scale * static_cast<int>(std::string(text).size());
  image.fillRect(std::min(x0, x1 - text_w) - 3 * scale, y - 13 * scale, x1 + 3 * scale,
                 y + 3 * scale, Rgb{20, 20, 20});
  image.drawLine(x0, y, x1, y, white, std::max(1, scale));
  image.drawLine(x0, y - 3 * scale, x0, y, white, 1);
  image.drawLine(x1, y - 3 * scale, x1, y, white, 1);
  image.drawText(x1 - text_w, y - 11 * scale, text, white, scale);
}

std::vector<LegendEntry> BirdEyeView::legend(const std::vector<BevBox>& boxes) const {
  std::vector<LegendEntry> out;
  std::vector<std::string> classes;
  bool truth = false, detections = false;
  for (const BevBox& b : boxes) {
    if (std::find(classes.begin(), classes.end(), b.class_name) == classes.end())
      classes.push_back(b.class_name);
    (b.ground_truth ? truth : detections) = true;
  }
  std::sort(classes.begin(), classes.end());
  for (const std::string& c : classes)
    out.push_back({c, labelColour(c), LegendEntry::Style::kSwatch});
  const Rgb grey{200, 200, 200};
  if (truth) out.push_back({"ground truth", grey, LegendEntry::Style::kThinLine});
  if (detections) out.push_back({"detection", grey, LegendEntry::Style::kThickLine});
  out.push_back({"sensor (ego car)", options_.sensor_colour, LegendEntry::Style::kOutline});
  return out;
}

RgbImage BirdEyeView::render(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                             const std::vector<KittiObject>& labels, const KittiCalibration* calib,
                             const std::string& title) const {
  return render(cloud,
                options_.draw_labels && calib != nullptr ? boxesFromLabels(labels, *calib)
                                                         : std::vector<BevBox>{},
                title);
}

RgbImage BirdEyeView::render(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                             const std::vector<BevBox>& boxes, const std::string& title) const {
  RgbImage image(imageWidth(), imageHeight(), options_.background);
  drawRangeRings(image);
  drawCloud(image, cloud);
  // Ground truth first: a detection drawn on its object stays visible.
  for (const bool truth : {true, false})
    for (const BevBox& b : boxes)
      if (b.ground_truth == truth)
        drawBox(image, b.box, labelColour(b.class_name), truth ? 1 : options_.box_thickness);
  drawSensor(image);
  if (options_.draw_scale) drawScale(image);
  if (options_.draw_legend) drawLegend(image, legend(boxes), textScale());
  if (!title.empty()) {
    const int scale = std::max(2, image.width() / 300);
    image.drawText(6 * scale, 6 * scale, title, {255, 255, 255}, scale);
  }
  return image;
}

RgbImage concatenateHorizontally(const std::vector<RgbImage>& images, int gap, Rgb gap_colour) {
  if (images.empty()) return RgbImage(1, 1, gap_colour);
  int width = 0, height = 0;
  for (const auto& im : images) {
    width += im.width();
    height = std::max(height, im.height());
  }
  width += gap * static_cast<int>(images.size() - 1);
  RgbImage out(width, height, gap_colour);
  int x0 = 0;
  for (const auto& im : images) {
    for (int y = 0; y < im.height(); ++y)
      for (int x = 0; x < im.width(); ++x) out.setPixel(x0 + x, y, im.pixel(x, y));
    x0 += im.width() + gap;
  }
  return out;
}

}  // namespace pcl_vote3deep
