// vote3deep_eval: KITTI object benchmark evaluation of a results folder against a label folder
// -- image-plane, bird's-eye-view and 3D AP and AOS, 11-point and 40-point interpolation --
// printed as tables, optionally by range from the sensor (--range-bins) and written as JSON and as
// PR curve plots.
//
//   vote3deep_eval RESULTS_DIR --labels LABEL_DIR [--calib DIR] [--split FILE] [--json FILE] ...
//
// (--gt and --results are the old spellings of --labels and RESULTS_DIR: still accepted for one
// release, with a deprecation warning.)
#include <boost/program_options.hpp>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "app_common.h"
#include "pcl_vote3deep/evaluation/box_errors.h"
#include "pcl_vote3deep/evaluation/detection_projection.h"
#include "pcl_vote3deep/evaluation/evaluation_report.h"
#include "pcl_vote3deep/evaluation/kitti_bev_frames.h"
#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/evaluation/label_frames.h"
#include "pcl_vote3deep/evaluation/range_bins.h"
#include "pcl_vote3deep/io/file_io.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

int run(int argc, char** argv) {
  std::string gt_dir, results_dir, calib_dir, split,
      metric = "all", json_path, plots_dir, image_dir, compare_dir, compare_json, box_errors;
  bool box_errors_list = false;
  bool loose = false, project = false, recall_sampled = false, range_bins = false,
       score_separation = false;
  int bootstrap = 0;
  double confidence = 0.9;
  std::uint64_t seed = 1;
  po::options_description desc(
      "vote3deep_eval: evaluate KITTI-format results (16 fields with score; a missing file is a\n"
      "frame without detections) against KITTI labels by the object benchmark's rules.\n"
      "usage: vote3deep_eval RESULTS_DIR --labels LABEL_DIR [options]\n"
      "Options");
  desc.add_options()("help,h", "show this help")("labels", po::value(&gt_dir),
                                                 "ground-truth label folder (label_2)")(
      "input", po::value(&results_dir),
      "RESULTS_DIR (positional): result folder, one <id>.txt per frame")(
      "calib", po::value(&calib_dir), "calibration folder (calib), needed by --project-3d")(
      "split", po::value(&split), "file of frame ids to evaluate (default: every label file)")(
      "metric", po::value(&metric)->default_value("all"), "image (2D AP and AOS), bev, 3d or all")(
      "json", po::value(&json_path),
      "write {metric: {class: {difficulty: {AP_11, "
      "AP_40, n_gt}}}} to this file")("plots", po::value(&plots_dir),
                                      "write PR curve PNGs and CSVs into this folder")(
      "range-bins", po::bool_switch(&range_bins),
      "also evaluate by range from the sensor, 0-20, 20-40 and 40+ m (ground truth and "
      "detections each by their own box centre's ground-plane distance, as the Waymo metrics "
      "break down by range): tables, and a \"range\" key in --json")(
      "score-separation", po::bool_switch(&score_separation),
      "also compare the scores of true and false detections (moderate, every detection "
      "taken): counts, quantiles, AUC of true against false; a table per metric and a "
      "\"score_separation\" key in --json")(
      "recall-sampled", po::bool_switch(&recall_sampled),
      "print AP sampled at actual recall levels instead of the benchmark's threshold-index "
      "sampling, which caps AP for classes with under 40 ground-truth objects")(
      "loose", po::bool_switch(&loose),
      "minimum overlap 0.5 / 0.25 / 0.25 instead of 0.7 / 0.5 / 0.5")(
      "project-3d", po::bool_switch(&project),
      "recompute each result's 2D box by projecting its 3D box with --calib and discard "
      "results outside the image (as the paper does)")(
      "image-dir", po::value(&image_dir),
      "image_2 folder giving each frame's image size for --project-3d (default: next to --gt)")(
      "bootstrap", po::value(&bootstrap)->default_value(0),
      "also give every AP a percentile-bootstrap interval over frames from this many "
      "resamples (e.g. 1000; frames drawn with replacement; printed and in --json)")(
      "confidence", po::value(&confidence)->default_value(0.9),
      "central coverage of the --bootstrap interval, in (0, 1)")(
      "seed", po::value(&seed)->default_value(1), "seed of the --bootstrap resamples")(
      "compare", po::value(&compare_dir),
      "a second result folder: print AP(--results) - AP(--compare) per class and difficulty with "
      "its paired-bootstrap interval (both drawn on the same frames; --bootstrap resamples, "
      "1000 if not given) and how often each led")("compare-json", po::value(&compare_json),
                                                   "write the --compare figures to this JSON file")(
      "box-errors", po::value(&box_errors),
      "CLASS: also match CLASS's detections to its labels in the bird's-eye view (sensor frame, "
      "through --calib; BEV IoU >= 0.3 or centres within 2 m, falling score, one each) and print "
      "by range the error distributions of the matched boxes (centre along and across the "
      "sensor's ray, size, heading) and which single component, taken from the label, would "
      "have lifted each match below the class's overlap over it (labels within hard "
      "difficulty; evaluation/box_errors.h)")("box-errors-list", po::bool_switch(&box_errors_list),
                                              "with --box-errors: also print every matched pair");
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (!app::parseCommandLine(
          argc, argv, desc, pos, vm,
          {{"--gt", "--labels"}, {"--results", "", "RESULTS_DIR as an argument"}}))
    return app::kExitSuccess;
  if (results_dir.empty()) throw app::UsageError("no RESULTS_DIR given");
  if (gt_dir.empty()) throw app::UsageError("--labels LABEL_DIR is required");
  if (metric != "image" && metric != "bev" && metric != "3d" && metric != "all")
    throw app::UsageError("--metric must be image, bev, 3d or all, not '" + metric + "'");
  if (project && calib_dir.empty()) throw app::UsageError("--project-3d needs --calib");
  if (!box_errors.empty() && calib_dir.empty())
    throw app::UsageError(
        "--box-errors needs --calib (the boxes are compared in the sensor frame)");
  if (box_errors_list && box_errors.empty())
    throw app::UsageError("--box-errors-list needs --box-errors CLASS");
  std::optional<KittiClass> box_errors_class;
  if (!box_errors.empty()) {
    for (KittiClass cls : kKittiClasses)
      if (kittiClassName(cls) == box_errors) box_errors_class = cls;
    if (!box_errors_class)
      throw app::UsageError("--box-errors must be Car, Pedestrian or Cyclist, not '" + box_errors +
                            "'");
  }
  if (bootstrap < 0 || bootstrap > 1000000)
    throw app::UsageError("--bootstrap must be in [0, 1000000], not " + std::to_string(bootstrap));
  if (!(confidence > 0.0 && confidence < 1.0))
    throw app::UsageError("--confidence must be in (0, 1)");
  if (!compare_dir.empty() && project)
    throw app::UsageError("--compare does not take --project-3d (project both folders first)");
  if (!compare_json.empty() && compare_dir.empty())
    throw app::UsageError("--compare-json needs --compare");
  const int compare_resamples = bootstrap > 0 ? bootstrap : 1000;

  {
    std::vector<std::string> ids;
    if (split.empty()) {
      ids = listLabelIds(gt_dir);
      if (ids.empty()) throw IoError(gt_dir, "holds no label files (<id>.txt) to evaluate");
    } else {
      ids = readIdList(split);
      if (ids.empty()) throw IoError(split, "split file lists no frame ids");
    }
    std::vector<FrameLabels> gt = loadLabelFrames(gt_dir, ids, MissingLabelFile::kError);
    std::size_t with_results = 0;
    std::vector<FrameLabels> results = loadResultFrames(results_dir, ids, &with_results);
    std::cout << "result files: " << with_results << " of " << ids.size()
              << " ground-truth frames have one in " << results_dir
              << " (a missing file counts as no detections)\n";
    if (with_results == 0)
      throw IoError(results_dir, "none of the " + std::to_string(ids.size()) +
                                     " ground-truth frames has a result file <id>.txt here "
                                     "(ids must match the label files, e.g. " +
                                     ids.front() + ".txt)");

    if (project) {
      if (image_dir.empty()) image_dir = (fs::path(gt_dir).parent_path() / "image_2").string();
      std::size_t kept = 0, discarded = 0, default_size = 0;
      for (FrameLabels& f : results) {
        const KittiCalibration calib =
            KittiCalibration::load((fs::path(calib_dir) / (f.id + ".txt")).string());
        int w = kKittiImageWidth, h = kKittiImageHeight;
        const std::string png = (fs::path(image_dir) / (f.id + ".png")).string();
        std::error_code ec;
        if (const auto size = readPngImageSize(png)) {
          w = size->first;
          h = size->second;
        } else if (fs::exists(png, ec)) {
          throw IoError(png, "not a readable PNG image (needed for the image size)");
        } else {
          ++default_size;
        }
        const ProjectionStats st = projectDetectionsToImage(f.objects, calib, w, h);
        kept += st.kept;
        discarded += st.discarded;
      }
      std::cout << "projected 3D results into the image: " << kept << " kept, " << discarded
                << " discarded (outside the image)";
      if (default_size > 0)
        std::cout << "; " << default_size << " frame(s) without an image in " << image_dir
                  << " used KITTI's " << kKittiImageWidth << "x" << kKittiImageHeight;
      std::cout << "\n";
    }

    KittiEvaluator::Options opt;
    opt.loose_overlap = loose;
    opt.selectMetrics(metric);  // checked above, with the option's name
    opt.bootstrap.resamples = bootstrap;
    opt.bootstrap.confidence = confidence;
    opt.bootstrap.seed = seed;
    const KittiEvaluator evaluator(opt);
    const KittiEvaluationResult result = evaluator.evaluate(gt, results);
    std::vector<KittiRangeEvaluation> ranges;
    if (range_bins) ranges = evaluateByRange(evaluator, gt, results, kittiDefaultRangeBins());
    std::vector<KittiScoreSeparationEntry> separations;
    if (score_separation)
      separations = kittiScoreSeparations(evaluator, gt, results, result.metrics());

    std::cout << "KITTI object evaluation: " << ids.size() << " frames, minimum overlap "
              << (loose ? "0.5 / 0.25 / 0.25" : "0.7 / 0.5 / 0.5")
              << " (Car / Pedestrian / Cyclist)\n\n";
    for (KittiMetric m : result.metrics())
      std::cout << formatKittiResultTable(result, m, recall_sampled) << "\n";
    for (KittiMetric m : result.metrics())
      if (m != KittiMetric::kAos) std::cout << formatKittiPrecisionAtRecallTable(result, m) << "\n";
    if (bootstrap > 0)
      for (KittiMetric m : result.metrics())
        std::cout << formatKittiIntervalTable(result, m, recall_sampled) << "\n";
    for (KittiMetric m : result.metrics())
      if (!ranges.empty()) std::cout << formatKittiRangeTable(ranges, m, recall_sampled) << "\n";
    if (!separations.empty()) std::cout << formatScoreSeparationTable(separations) << "\n";
    if (!recall_sampled)
      for (KittiClass cls : kKittiClasses) {
        const KittiMetric m = result.metrics().front();
        const int n = result.get(m, cls, KittiDifficulty::kModerate).n_gt;
        if (n > 0 && n < kKittiRecallSamples - 1)
          std::cout << "note: " << kittiClassName(cls) << " moderate counts " << n
                    << " ground-truth object(s), under 40: the benchmark's sampling caps its AP "
                       "(a perfect detector: 11-point "
                    << 100.0 * ((n + 3) / 4) / 11.0 << ", 40-point " << 100.0 * (n - 1) / 40.0
                    << "); --recall-sampled gives AP at actual recall levels\n";
      }
    if (box_errors_class) {
      std::vector<KittiCalibration> calibs;
      std::vector<std::string> names;
      for (const FrameLabels& f : gt) {
        calibs.push_back(KittiCalibration::load((fs::path(calib_dir) / (f.id + ".txt")).string()));
        names.push_back(f.id);
      }
      const std::vector<BevFrame> frames = kittiBevFrames(gt, results, calibs);
      BoxErrorParameters bp;
      bp.type = box_errors;
      const std::vector<BoxError> errors = matchBoxErrors(frames, bp);
      const double target = kittiMinOverlap(*box_errors_class, loose);
      std::cout << "box errors of " << box_errors << " (labels within hard difficulty, every "
                << "result; detection - label):\n\n"
                << boxErrorTables(summariseBoxErrors(frames, errors, box_errors,
                                                     kittiDefaultRangeBins(), target),
                                  target)
                << "\n";
      if (box_errors_list) std::cout << boxErrorList(errors, names) << "\n";
    }
    if (!compare_dir.empty()) {
      std::size_t compare_found = 0;
      const std::vector<FrameLabels> other = loadResultFrames(compare_dir, ids, &compare_found);
      if (compare_found == 0)
        throw IoError(compare_dir, "none of the " + std::to_string(ids.size()) +
                                       " ground-truth frames has a result file <id>.txt here");
      KittiBootstrapOptions bo = opt.bootstrap;
      bo.resamples = compare_resamples;
      std::cout << "difference " << results_dir << " - " << compare_dir << ", 11-point "
                << (recall_sampled ? "AP at actual recall levels" : "AP")
                << ", percentage points, with its " << 100.0 * confidence
                << " % paired-bootstrap interval and the share of resamples each led ("
                << bo.resamples << " resamples of " << ids.size() << " frames)\n";
      const std::vector<KittiComparisonEntry> compared = evaluator.compare(gt, results, other, bo);
      std::cout << formatKittiComparisonTable(compared, recall_sampled);
      std::cout << "\n";
      if (!compare_json.empty()) {
        writeWholeFile(compare_json, kittiComparisonToJson(compared) + "\n");
        std::cout << "wrote " << compare_json << "\n";
      }
    }
    if (!json_path.empty()) {
      writeKittiResultJson(result, json_path, ranges, separations);
      std::cout << "wrote " << json_path << "\n";
    }
    if (!plots_dir.empty()) {
      const auto files = saveKittiPrCurves(result, plots_dir);
      std::cout << "wrote " << files.size() << " PR curve files to " << plots_dir << "\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return app::runApp("vote3deep_eval", argc, argv, run); }
