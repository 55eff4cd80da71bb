// BirdEyeView: renders a velodyne cloud top-down into an RgbImage -- points coloured by height or
// by reflectance, range rings, the sensor, sensor-frame boxes (ground truth thin, detections
// thick, both in their class colour, heading edge marked; KITTI labels through their
// calibration), a legend and a distance scale -- plus a side-by-side layout of several views
// with titles, e.g. a simulated frame next to a real one.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

#include "pcl_vote3deep/geometry/oriented_box.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/render/image_legend.h"
#include "pcl_vote3deep/render/rgb_image.h"

namespace pcl_vote3deep {

/// How points are coloured.
enum class BevColourMode { Height, Reflectance };

struct BirdEyeViewOptions {
  /// Area shown, velodyne frame (m): x forward (image up), y left (image left).
  double x_min = -20.0, x_max = 60.0;
  double y_min = -40.0, y_max = 40.0;
  double resolution = 0.1;  ///< metres per pixel
  BevColourMode colour = BevColourMode::Height;
  /// Height colour range (m, velodyne z): the ground (~-1.73 m on KITTI) dark, objects bright.
  double z_min = -1.9, z_max = -0.1;
  Rgb background{0, 0, 0};
  float point_alpha = 0.9f;       ///< points are blended, dense areas saturate
  double range_ring_step = 10.0;  ///< metres between range rings (0: none)
  bool draw_labels = true;
  bool draw_dont_care = false;  ///< KITTI DontCare lines carry no 3D box; off by default
  int box_thickness = 2;        ///< detections; ground truth is drawn 1 pixel wide
  bool draw_legend = true;      ///< the key at the bottom left (class colours, outlines, sensor)
  bool draw_scale = true;       ///< a distance scale bar at the bottom right
  Rgb sensor_colour{255, 150, 40};  ///< the recording car and the sensor (no class uses orange)
};

/// A box to draw: sensor frame, its class (for the colour), ground truth or a detection.
struct BevBox {
  OrientedBox box;
  std::string class_name;
  bool ground_truth = false;
};

class BirdEyeView {
 public:
  BirdEyeView() = default;
  explicit BirdEyeView(const BirdEyeViewOptions& o) : options_(o) {}
  void setOptions(const BirdEyeViewOptions& o) { options_ = o; }
  const BirdEyeViewOptions& getOptions() const { return options_; }

  int imageWidth() const;
  int imageHeight() const;
  /// Pixel (column, row) of a velodyne (x, y); fractional, may lie outside the image.
  void toPixel(double x, double y, double& col, double& row) const;

  /// A new image with range rings, the cloud, the boxes (if labels and calib are given: lines
  /// with a score are detections, the others ground truth), the sensor, the legend, the scale
  /// and an optional title at the top left.
  RgbImage render(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                  const std::vector<KittiObject>& labels = {},
                  const KittiCalibration* calib = nullptr, const std::string& title = "") const;
  /// The same with sensor-frame boxes (e.g. detections read from JSON).
  RgbImage render(const pcl::PointCloud<pcl::PointXYZI>& cloud, const std::vector<BevBox>& boxes,
                  const std::string& title = "") const;
  /// KITTI label lines as sensor-frame boxes through calib (DontCare and boxless lines skipped
  /// unless draw_dont_care); lines with a score become detections.
  std::vector<BevBox> boxesFromLabels(const std::vector<KittiObject>& labels,
                                      const KittiCalibration& calib) const;

  void drawRangeRings(RgbImage& image) const;
  void drawCloud(RgbImage& image, const pcl::PointCloud<pcl::PointXYZI>& cloud) const;
  void drawLabels(RgbImage& image, const std::vector<KittiObject>& labels,
                  const KittiCalibration& calib) const;
  /// A sensor-frame box's footprint with its heading marked (e.g. a detection).
  void drawBox(RgbImage& image, const OrientedBox& box, Rgb colour, int thickness = 2) const;
  void drawSensor(RgbImage& image) const;
  /// A bar of a round length (1, 2, 5, 10, 20 or 50 m: the longest under a fifth of the width)
  /// at the bottom right, labelled with its length and the range-ring step.
  void drawScale(RgbImage& image) const;
  /// The legend of a view of `boxes`: the colour of each class present, the ground-truth and
  /// detection outlines present, the sensor.
  std::vector<LegendEntry> legend(const std::vector<BevBox>& boxes) const;
  /// Text scale of the legend, scale and title for this view's size.
  int textScale() const;

  /// Colour of a label type (Car green, Pedestrian red, Cyclist yellow, Van/Truck cyan, ...).
  static Rgb labelColour(const std::string& type);
  /// The point colour map of t in [0, 1]: dark blue - blue - cyan - white (no box colours).
  static Rgb colourMap(double t);

 private:
  BirdEyeViewOptions options_;
};

/// Places images left to right (top-aligned) with a gap of `gap` pixels of `gap_colour`.
RgbImage concatenateHorizontally(const std::vector<RgbImage>& images, int gap = 8,
                                 Rgb gap_colour = {255, 255, 255});

}  // namespace pcl_vote3deep
