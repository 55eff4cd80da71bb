// vote3deep_bev: bird's-eye-view PNG of one or more LiDAR frames side by side, with their KITTI
// label boxes -- e.g. a simulated frame next to a real one.
//
//   vote3deep_bev -o bev.png data/kitti_sample:000000 /tmp/sim:000003
//   vote3deep_bev -o bev.png frame.bin --labels frame.txt --calib calib.txt
//   vote3deep_bev -o bev.png data/kitti_sample:000000 --detections results/000000.json
//
// An INPUT is a cloud file (.bin, .pcd, .ply; an existing file wins, so names holding ':' work)
// or DIR:ID (a KITTI-layout or plain folder read through FrameSource; its labels and
// calibration are drawn when present).  --detections draws vote3deep_detect's result file of
// either format (a KITTI .txt or a sensor-frame .json) over it.  The picture has a legend and a
// distance scale.  A bad input is named and skipped, the others are drawn,
// and the exit status is 3 (app_common.h); with no readable input nothing is written (exit 1).
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/render/bird_eye_view.h"
#include "result_files.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

struct Input {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  std::vector<KittiObject> labels;
  std::optional<KittiCalibration> calib;
  std::string name;
  std::vector<BevBox> boxes;  ///< ground truth (with a calibration) and detections
};

Input loadInput(const std::string& spec, const std::string& labels, const std::string& calib,
                const std::string& detections, const BirdEyeView& bev) {
  Input in;
  std::error_code ec;
  const auto colon = spec.rfind(':');
  const bool is_file = std::filesystem::exists(spec, ec);
  if (!is_file && colon != std::string::npos && colon > 0 && colon + 1 < spec.size() &&
      spec.find('/', colon) == std::string::npos) {
    const std::string dir = spec.substr(0, colon), id = spec.substr(colon + 1);
    if (!std::filesystem::is_directory(dir, ec))
      throw IoError(spec, "neither a file nor DIR:ID (no folder '" + dir + "')");
    FrameSource src(dir);
    src.loadCloud(id, in.cloud);
    in.labels = src.loadLabels(id).value_or(std::vector<KittiObject>{});
    in.calib = src.loadCalibration(id);
    in.name = id;
  } else {
    loadPointCloud(spec, in.cloud);
    in.name = spec.substr(spec.find_last_of('/') + 1);
  }
  if (!labels.empty()) in.labels = readKittiLabels(labels);
  if (!calib.empty()) in.calib = KittiCalibration::load(calib);
  if (in.calib) in.boxes = bev.boxesFromLabels(in.labels, *in.calib);
  if (!detections.empty()) {
    const std::vector<BevBox> d = app::readResultBoxes(detections, in.calib, bev);
    in.boxes.insert(in.boxes.end(), d.begin(), d.end());
  }
  return in;
}

// Largest panel drawn (pixels per side): a typo in --resolution must not allocate gigabytes.
constexpr double kMaxPanelSide = 20000;

int run(int argc, char** argv) {
  {
    std::string out, labels, calib, colour, detections;
    std::vector<std::string> inputs, titles;
    BirdEyeViewOptions opt;
    po::options_description desc(
        "vote3deep_bev: bird's-eye-view PNG of LiDAR frames side by side\n"
        "usage: vote3deep_bev INPUT [INPUT...] -o OUT.png\n"
        "  INPUT: DIR:ID (KITTI-layout / cloud folder, labels and calib drawn when present)\n"
        "         or a cloud file (.bin/.pcd/.ply)\noptions");
    desc.add_options()("help,h", "this help")("output,o", po::value(&out), "PNG file to write")(
        "input", po::value(&inputs)->composing(), "input frames (positional)")(
        "labels", po::value(&labels), "label_2 file for a single cloud-file input")(
        "detections", po::value(&detections),
        "vote3deep_detect result file for a single input: KITTI .txt (through --calib or the "
        "frame's calibration; without one in KITTI's axes without a calibration) or .json")(
        "calib,c", po::value(&calib), "calib file for a single cloud-file input")(
        "title", po::value(&titles)->composing(), "title per input (repeat; default: the id)")(
        "colour", po::value(&colour)->default_value("height"), "height | reflectance")(
        "x-min", po::value(&opt.x_min)->default_value(opt.x_min), "area shown (m, forward)")(
        "x-max", po::value(&opt.x_max)->default_value(opt.x_max), "")(
        "y-min", po::value(&opt.y_min)->default_value(opt.y_min), "area shown (m, left)")(
        "y-max", po::value(&opt.y_max)->default_value(opt.y_max), "")(
        "resolution", po::value(&opt.resolution)->default_value(opt.resolution), "m per pixel");
    po::positional_options_description pos;
    pos.add("input", -1);
    po::variables_map vm;
    if (!app::parseCommandLine(argc, argv, desc, pos, vm, {{"--out", "--output", "-o/--output"}}))
      return app::kExitSuccess;
    if (inputs.empty()) throw app::UsageError("no INPUT given");
    if (out.empty()) throw app::UsageError("-o/--output OUT.png is required");
    if ((!labels.empty() || !calib.empty() || !detections.empty()) && inputs.size() != 1)
      throw app::UsageError("--labels / --calib / --detections need exactly one INPUT");
    if (colour == "height")
      opt.colour = BevColourMode::Height;
    else if (colour == "reflectance")
      opt.colour = BevColourMode::Reflectance;
    else
      throw app::UsageError("--colour must be height or reflectance, not '" + colour + "'");
    for (const double v : {opt.x_min, opt.x_max, opt.y_min, opt.y_max, opt.resolution})
      if (!std::isfinite(v))
        throw app::UsageError("--x-min/--x-max/--y-min/--y-max/--resolution must be finite");
    if (!(opt.resolution > 0) || opt.x_max <= opt.x_min || opt.y_max <= opt.y_min)
      throw app::UsageError(
          "empty area (--x-min >= --x-max or --y-min >= --y-max) or --resolution <= 0");
    const double side = std::max(opt.x_max - opt.x_min, opt.y_max - opt.y_min) / opt.resolution;
    if (side > kMaxPanelSide)
      throw app::UsageError("--resolution " + std::to_string(opt.resolution) +
                            " gives a panel of " + std::to_string(static_cast<long long>(side)) +
                            " pixels per side; at most " +
                            std::to_string(static_cast<int>(kMaxPanelSide)));

    const BirdEyeView bev(opt);
    std::vector<RgbImage> images;
    app::BatchFailures failures;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      try {
        const app::InputScope scope(inputs[i]);
        const Input in = loadInput(inputs[i], labels, calib, detections, bev);
        const std::string title = i < titles.size() ? titles[i] : in.name;
        images.push_back(bev.render(in.cloud, in.boxes, title));
        std::cout << inputs[i] << ": " << in.cloud.size() << " points, " << in.labels.size()
                  << " labels, " << in.boxes.size() << " boxes drawn\n";
      } catch (const std::exception& e) {
        failures.fail(inputs[i], e);
      }
    }
    if (images.empty())
      throw std::runtime_error("none of the " + std::to_string(inputs.size()) +
                               " inputs could be read; nothing written");
    {
      const app::InputScope scope(out);
      concatenateHorizontally(images).savePng(out);
    }
    std::cout << "wrote " << out << " (" << images.size() << " of " << inputs.size()
              << " inputs)\n";
    return failures.finish(inputs.size());
  }
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_bev", argc, argv, run); }
