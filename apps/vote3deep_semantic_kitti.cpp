// vote3deep_semantic_kitti: the objects of SemanticKITTI scans (a label for every point) as KITTI
// objects with boxes fitted to their instances (simulation/semantic_kitti_objects.h), and the
// scans as a real 360° judging set.
//
//   vote3deep_semantic_kitti DIR [--scans ID,ID] [--objects] [--list]
//   vote3deep_semantic_kitti DIR --scans ID,ID --judge RESULTS [--classes Car,Pedestrian]
//                            [--threshold T] [--min-points N] [--range-edges 20,40] [--box-errors]
//   vote3deep_semantic_kitti DIR [--scans ID,ID] --write-frames OUT
//
// DIR holds velodyne/ID.bin and labels/ID.label.  --objects (the default) prints the objects by
// class and range: count, returns (median), occlusion levels, KITTI difficulty, how many lie in
// the camera's view; --list every object.  --judge RESULTS scores the detections of RESULTS/ID.json
// (vote3deep_detect DIR/velodyne/ID.bin ... --format json -o RESULTS: the whole 360° scan, no
// --calib) against the fitted boxes: per class, recall and precision by range at BEV IoU 0.7 (Car)
// / 0.5, with 90 % Wilson intervals (evaluation/bev_recall_precision.h).  A truth counts when it
// has at least
// --min-points returns and lies within KITTI's hard difficulty; the others are ignored, as is a
// car detection on a van.  Detections scored below --threshold are left out (default: every
// detection in the files); --min-overlap sets the BEV IoU of a match for every class.
// --box-errors adds, per class and range, how the matched detections' boxes differ from the
// fitted ones (evaluation/box_errors.h).  --write-frames OUT writes every scan as KITTI training
// frames, one per camera-like view around the scan, labelled with its objects and DontCare over
// instances without a KITTI type (training/semantic_kitti_frames.h), for vote3deep_train.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/common/order_statistics.h"
#include "pcl_vote3deep/detection/detection_json.h"
#include "pcl_vote3deep/evaluation/bev_recall_precision.h"
#include "pcl_vote3deep/evaluation/box_errors.h"
#include "pcl_vote3deep/geometry/angle.h"
#include "pcl_vote3deep/kitti/semantic_kitti_labels.h"
#include "pcl_vote3deep/simulation/default_calibration.h"
#include "pcl_vote3deep/simulation/semantic_kitti_objects.h"
#include "pcl_vote3deep/training/semantic_kitti_frames.h"

namespace po = boost::program_options;
using namespace pcl_vote3deep;

namespace {

struct Scan {
  std::string id;
  std::vector<SemanticKittiObject> objects;
};

std::vector<KittiRangeBin> rangeBins(const std::vector<double>& edges) {
  std::vector<KittiRangeBin> bins;
  double lo = 0.0;
  for (const double e : edges) {
    if (!(e > lo)) throw app::UsageError("--range-edges must rise from above 0");
    bins.push_back({lo, e});
    lo = e;
  }
  bins.push_back({lo, std::numeric_limits<double>::infinity()});
  return bins;
}

std::string binLabel(const KittiRangeBin& b) {
  if (b.min_m == 0.0 && !std::isfinite(b.max_m)) return "all";
  char buf[48];
  if (std::isfinite(b.max_m))
    std::snprintf(buf, sizeof(buf), "%g-%g m", b.min_m, b.max_m);
  else
    std::snprintf(buf, sizeof(buf), "%g+ m", b.min_m);
  return buf;
}

void printObjects(const std::vector<Scan>& scans, const std::vector<KittiRangeBin>& bins) {
  std::printf(
      "| class | range | objects | returns (median) | occlusion 0 / 1 / 2 | easy / moderate / "
      "hard / none | in camera view |\n|---|---|---:|---:|---|---|---:|\n");
  std::map<std::string, std::vector<const SemanticKittiObject*>> by_type;
  for (const Scan& s : scans)
    for (const auto& o : s.objects) by_type[o.type].push_back(&o);
  std::vector<KittiRangeBin> rows = bins;
  rows.push_back(KittiRangeBin{});
  for (const auto& [type, objects] : by_type)
    for (const KittiRangeBin& bin : rows) {
      std::vector<double> returns;
      int occ[3] = {0, 0, 0}, diff[4] = {0, 0, 0, 0}, view = 0;
      for (const SemanticKittiObject* o : objects) {
        if (!bin.contains(o->range())) continue;
        returns.push_back(static_cast<double>(o->indices.size()));
        ++occ[std::clamp(o->occlusion, 0, 2)];
        ++diff[o->difficulty < 0 ? 3 : o->difficulty];
        view += o->in_camera_view ? 1 : 0;
      }
      if (returns.empty()) continue;
      std::printf("| %s | %s | %zu | %g | %d / %d / %d | %d / %d / %d / %d | %d |\n", type.c_str(),
                  binLabel(bin).c_str(), returns.size(), median(returns), occ[0], occ[1], occ[2],
                  diff[0], diff[1], diff[2], diff[3], view);
    }
}

/// One line per object; with detections (`results` not empty) the best BEV IoU of a detection of
/// its class and that detection's score.
void printList(const std::vector<Scan>& scans, const std::string& results) {
  std::printf(
      "| scan | class | instance | range (m) | returns | box x, y (m) | l x w x h (m) | yaw (deg) "
      "| "
      "visible | occlusion | difficulty |%s\n",
      results.empty() ? "" : " best IoU (score) |");
  for (const Scan& s : scans) {
    std::vector<Detection> detections;
    if (!results.empty())
      detections = readDetectionFrame((std::filesystem::path(results) / (s.id + ".json")).string())
                       .detections;
    for (const auto& o : s.objects) {
      std::printf(
          "| %s | %s | %d | %.1f | %zu | %.2f, %.2f | %.2f x %.2f x %.2f | %.0f | %.2f | %d | %d |",
          s.id.c_str(), o.type.c_str(), o.instance, o.range(), o.indices.size(),
          o.box.bottom_center.x(), o.box.bottom_center.y(), o.box.length, o.box.width, o.box.height,
          o.box.yaw * 180.0 / kPi, o.visible_fraction, o.occlusion, o.difficulty);
      if (!results.empty()) {
        double best = 0.0;
        float score = 0.0f;
        for (const Detection& d : detections)
          if (d.class_name == o.type && bevOverlap(d.box, o.box) > best)
            best = bevOverlap(d.box, o.box), score = d.score;
        std::printf(" %.2f (%.2f) |", best, score);
      }
      std::printf("\n");
    }
  }
}

std::string percent(const ProportionInterval& p, int n) {
  if (n == 0) return "–";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.2f [%.2f, %.2f]", p.estimate, p.lower, p.upper);
  return buf;
}

/// The scans' fitted boxes (counted: at least min_points returns and within KITTI's hard
/// difficulty) and the detections of RESULTS/ID.json.
std::vector<BevFrame> judgingFrames(const std::vector<Scan>& scans, const std::string& results,
                                    int min_points) {
  std::vector<BevFrame> frames;
  for (const Scan& s : scans) {
    BevFrame f;
    for (const auto& o : s.objects)
      f.truths.push_back(
          {o.type, o.box, static_cast<int>(o.indices.size()) >= min_points && o.difficulty >= 0});
    const std::string path = (std::filesystem::path(results) / (s.id + ".json")).string();
    for (const Detection& d : readDetectionFrame(path).detections)
      f.detections.push_back({d.class_name, d.score, d.box});
    frames.push_back(std::move(f));
  }
  return frames;
}

void printJudging(const std::vector<BevFrame>& frames, const std::vector<std::string>& classes,
                  float threshold, const std::vector<KittiRangeBin>& bins, double min_overlap) {
  std::printf(
      "| class | range | truths (ignored) | found | recall, 90 %% interval | detections "
      "(ignored) | true | precision, 90 %% interval |\n|---|---|---:|---:|---|---:|---:|---|\n");
  for (const std::string& c : classes) {
    BevMatchParameters p;
    p.type = c;
    if (c == "Car") p.neighbour_types = {"Van"};
    p.min_overlap = min_overlap > 0.0 ? min_overlap : c == "Car" ? 0.7 : 0.5;
    p.threshold = threshold;
    const auto counts = bevRecallPrecisionByRange(frames, p, bins);
    for (const BevRangeCounts& k : counts) {
      int ignored = 0;
      for (const BevFrame& f : frames)
        for (const BevTruth& t : f.truths)
          ignored +=
              t.type == c && !t.counted && k.bin.contains(t.box.bottom_center.head<2>().norm()) ? 1
                                                                                                : 0;
      std::printf("| %s | %s | %d (%d) | %d | %s | %d (%d) | %d | %s |\n", c.c_str(),
                  binLabel(k.bin).c_str(), k.truths, ignored, k.found,
                  percent(k.recall(), k.truths).c_str(), k.detections, k.ignored_detections,
                  k.true_detections, percent(k.precision(), k.detections).c_str());
    }
  }
}

int run(int argc, char** argv) {
  std::string dir, scans_text, judge, write_frames, classes_text = "Car,Pedestrian", threshold_text,
                                                    min_points_text = "10", edges_text = "20,40",
                                                    overlap_text;
  po::options_description desc(
      "vote3deep_semantic_kitti: SemanticKITTI instances as KITTI objects; a 360° judging "
      "set\nOptions");
  desc.add_options()("help,h", "show this help")(
      "dir", po::value(&dir), "SemanticKITTI folder (velodyne/ID.bin, labels/ID.label)")(
      "scans", po::value(&scans_text), "comma-separated scan ids (default: every labelled scan)")(
      "objects", "print the objects by class and range (the default without --judge)")(
      "list", "print every object (with --judge: the best BEV IoU of a detection of its class)")(
      "judge", po::value(&judge),
      "folder of detections files ID.json (vote3deep_detect --format json) of the scans: "
      "recall and precision by range")(
      "classes", po::value(&classes_text)->default_value(classes_text), "classes judged")(
      "threshold", po::value(&threshold_text),
      "leave out detections scored below this (default: every detection in the files)")(
      "min-points", po::value(&min_points_text)->default_value(min_points_text),
      "truths with fewer returns are ignored")(
      "range-edges", po::value(&edges_text)->default_value(edges_text), "range bin edges (m)")(
      "min-overlap", po::value(&overlap_text),
      "BEV IoU of a match for every class (default: KITTI's, 0.7 Car, 0.5 the others)")(
      "box-errors",
      "with --judge: also match each class's detections to the fitted boxes (BEV IoU >= 0.3 or "
      "centres within 2 m) and print by range the matched boxes' error distributions and which "
      "single component would have lifted each match over the overlap (with --list: every "
      "pair; evaluation/box_errors.h)")(
      "write-frames", po::value(&write_frames),
      "write the scans as KITTI training frames into this folder: one frame per camera-like "
      "view around each scan (ID_vK), labelled with the scan's objects in that view and "
      "DontCare over instances without a KITTI type (training/semantic_kitti_frames.h)");
  po::positional_options_description pos;
  pos.add("dir", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(argc, argv, desc, pos, vm)) return app::kExitSuccess;
  if (dir.empty()) throw app::UsageError("DIR is required (see --help)");
  if (!write_frames.empty() && (!judge.empty() || vm.count("list") || vm.count("objects")))
    throw app::UsageError("--write-frames takes no --judge, --list or --objects");
  if (vm.count("box-errors") && judge.empty())
    throw app::UsageError("--box-errors needs --judge RESULTS");
  const std::vector<KittiRangeBin> bins =
      rangeBins(app::parseRealList("--range-edges", edges_text));
  const int min_points = app::parseInteger<int>("--min-points", min_points_text, 0, 1 << 30);
  const float threshold = threshold_text.empty()
                              ? -std::numeric_limits<float>::infinity()
                              : static_cast<float>(app::parseReal("--threshold", threshold_text));
  const std::vector<std::string> classes = app::parseNameList("--classes", classes_text);
  const double min_overlap =
      overlap_text.empty() ? 0.0 : app::parseReal("--min-overlap", overlap_text, 1e-6, 1.0);

  const app::InputScope scope(dir);
  const std::vector<std::string> ids =
      selectSemanticKittiScans(dir, scans_text.empty() ? std::vector<std::string>{}
                                                       : app::parseNameList("--scans", scans_text));
  const KittiCalibration calib = defaultKittiCalibration();
  if (!write_frames.empty()) {
    std::error_code ec;
    if (std::filesystem::equivalent(write_frames, dir, ec))
      throw app::UsageError("--write-frames " + write_frames + " is the SemanticKITTI folder");
    const SemanticKittiFrameCounts n = writeSemanticKittiFrames(dir, ids, write_frames, calib);
    std::string objects;
    for (const auto& [type, count] : n.objects)
      objects += (objects.empty() ? "" : ", ") + std::to_string(count) + " " + type;
    std::printf("wrote %d frames (%d scans, %zu views each) to %s: %s labels, %d DontCare\n",
                n.frames, n.scans, n.scans ? static_cast<std::size_t>(n.frames / n.scans) : 0,
                write_frames.c_str(), objects.empty() ? "no object" : objects.c_str(), n.dont_care);
    return app::kExitSuccess;
  }
  std::vector<Scan> scans;
  for (const std::string& id : ids) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    const auto labels = loadSemanticKittiScan(dir, id, cloud);
    scans.push_back({id, semanticKittiObjects(cloud, labels, calib)});
  }
  std::printf("%zu scans: %s\n\n", ids.size(), app::joinNames(ids).c_str());
  if ((judge.empty() && !vm.count("list")) || vm.count("objects")) printObjects(scans, bins);
  if (vm.count("list")) {
    std::printf("\n");
    printList(scans, judge);
  }
  if (!judge.empty()) {
    std::printf("\n");
    const std::vector<BevFrame> frames = judgingFrames(scans, judge, min_points);
    printJudging(frames, classes, threshold, bins, min_overlap);
    if (vm.count("box-errors")) {
      std::vector<std::string> names;
      for (const Scan& s : scans) names.push_back(s.id);
      for (const std::string& c : classes) {
        BoxErrorParameters bp;
        bp.type = c;
        bp.threshold = threshold;
        const std::vector<BoxError> errors = matchBoxErrors(frames, bp);
        const double target = min_overlap > 0.0 ? min_overlap : c == "Car" ? 0.7 : 0.5;
        std::printf(
            "\nbox errors of %s (detection - fitted box):\n\n%s", c.c_str(),
            boxErrorTables(summariseBoxErrors(frames, errors, c, bins, target), target).c_str());
        if (vm.count("list")) std::printf("\n%s", boxErrorList(errors, names).c_str());
      }
    }
  }
  return app::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_semantic_kitti", argc, argv, run); }
