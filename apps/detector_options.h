// detector_options.h: the one home of "the options a user gave -> the detector's configuration",
// for vote3deep_detect, vote3deep_demo and the ROS node (whose parameters are the same options
// under other names).  Each front end parses its own syntax (command line, ROS parameters) into
// a DetectorOptions; loadDetectorModels and configureDetector do the rest the same way for all,
// so a value one of them refuses (an unknown class in a refinement list, a class without a
// model) is refused by the others, each naming its own spelling of the option.
// Header-only, for the apps and the ROS node.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app_common.h"
#include "model_directory.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/bundled_model_directory.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/kitti/default_refinement.h"

namespace pcl_vote3deep {
namespace app {

/// How a front end spells each option in its messages.
struct DetectorOptionNames {
  std::string models, classes, orientations, threads, threshold, crop, nms_overlap, intensity_scale,
      refine_heading, refine_centre, refine_box, score_search;

  /// The apps' command-line options: "--classes", "--refine-box", ...
  static DetectorOptionNames commandLine() {
    return {"--models",         "--classes",       "--orientations", "--threads",
            "--threshold",      "--crop",          "--nms-overlap",  "--intensity-scale",
            "--refine-heading", "--refine-centre", "--refine-box",   "--score-search"};
  }
  /// The ROS node's private parameters: "~classes", "~refine_box", ...
  static DetectorOptionNames rosParameters() {
    return {"~models",          "~classes",       "~orientations", "~threads",
            "~score_threshold", "~crop_box",      "~nms_overlap",  "~intensity_scale",
            "~refine_heading",  "~refine_centre", "~refine_box",   "~score_search"};
  }
};

/// The options given; each unset one keeps what the models ask for (configureFromModels) or the
/// detector's default.
struct DetectorOptions {
  DetectorOptionNames names = DetectorOptionNames::commandLine();
  std::string models_dir;                       ///< empty: the bundled models
  std::set<std::string> classes;                ///< empty: every class of the models folder
  int orientations = 0;                         ///< 0: the models'
  int threads = 0;                              ///< 0: all cores
  float intensity_scale = kAutoIntensityScale;  ///< Vote3DeepDetector::setIntensityScale
  std::optional<std::array<double, 6>> crop;    ///< xmin, ymin, zmin, xmax, ymax, zmax
  std::optional<double> nms_overlap, threshold;
  std::optional<NmsOverlap> nms_measure;
  std::map<std::string, ScoreSearch> score_search;  ///< Vote3DeepDetector::setScoreSearch
  /// The refinement lists as given (class names or "none"); checked against the loaded models.
  std::optional<std::string> refine_heading, refine_centre, refine_box;

  /// The models folder used: models_dir, or the bundled one.
  std::string modelDirectory() const {
    return models_dir.empty() ? bundledModelDirectory() : models_dir;
  }
};

/// Help text and parser of --score-search CLASS=STRIDE,MARGIN[,STRIDE_Y] (Vote3DeepDetector::
/// setScoreSearch), into `searches`.
inline const char* const kScoreSearchHelp =
    "CLASS=STRIDE,MARGIN[,STRIDE_Y] (repeatable): that class's score layer searched coarse to "
    "fine, first on every STRIDE-th column in x (and STRIDE_Y-th in y), then around the cells "
    "scoring above the threshold - MARGIN there (default: the model's; 1,0 every cell, exact; "
    "docs/detection.md: score search)";
inline void parseScoreSearch(const std::string& name, const std::string& text,
                             std::map<std::string, ScoreSearch>& searches) {
  const auto eq = text.find('=');
  if (eq == 0 || eq == std::string::npos)
    throw UsageError(name + " '" + text + "' is not CLASS=STRIDE,MARGIN[,STRIDE_Y]");
  try {
    searches[text.substr(0, eq)] = pcl_vote3deep::parseScoreSearch(text.substr(eq + 1));
  } catch (const std::invalid_argument& e) {
    throw UsageError(name + " " + text.substr(0, eq) + ": " + e.what());
  }
}

/// The refinement options addRefinementOptions parsed into `r`, those the user gave.
inline void setRefinementOptions(DetectorOptions& o,
                                 const boost::program_options::variables_map& vm,
                                 const RefinementOptions& r) {
  if (vm.count("refine-heading")) o.refine_heading = r.heading;
  if (vm.count("refine-centre")) o.refine_centre = r.centre;
  if (vm.count("refine-box")) o.refine_box = r.box;
}

/// The models of o.modelDirectory() for o.classes (loadModelDirectory; a class without a model
/// names o.names.classes).
inline std::vector<Model> loadDetectorModels(const DetectorOptions& o) {
  const std::string dir = o.modelDirectory();
  InputScope scope(dir);
  return loadModelDirectory(dir, o.classes, o.names.classes);
}

/// The detector with `models` and their defaults, overridden by the options given.  Throws
/// UsageError naming the option (in o.names' spelling) for a refinement list naming a class the
/// models do not have, or a value the detector refuses.
template <typename PointT>
void configureDetector(Vote3DeepDetector<PointT>& detector, const std::vector<Model>& models,
                       const DetectorOptions& o) {
  detector.setModels(models);  // configureFromModels: each model's own defaults
  if (o.orientations > 0) detector.setNumOrientations(o.orientations);
  detector.setNumThreads(o.threads);
  try {
    detector.setIntensityScale(o.intensity_scale);
  } catch (const std::invalid_argument& e) {
    throw UsageError(o.names.intensity_scale + ": " + e.what());
  }
  std::set<std::string> loaded;
  for (const Model& m : models) loaded.insert(m.metadata.class_name);
  if (o.refine_heading) {
    // The option replaces the models' heading choices: the listed classes get the closeness
    // search, every other class its bin's heading (no principal-axis heading either).
    detector.setHeadingRefinement(
        parseRefinedClasses(o.names.refine_heading, *o.refine_heading, &loaded));
    detector.setPrincipalAxisHeading({});
  }
  if (o.refine_centre)
    detector.setCentreRefinement(
        parseRefinedClasses(o.names.refine_centre, *o.refine_centre, &loaded));
  if (o.refine_box) {
    detector.setBoxFit(parseRefinedClasses(o.names.refine_box, *o.refine_box, &loaded));
    supplyDefaultBoxFitPriors(detector);  // KITTI's sizes for models without a prior
  }
  if (o.crop) {
    const std::array<double, 6>& c = *o.crop;
    for (int a = 0; a < 3; ++a)
      if (!(c[a] < c[a + 3]))
        throw UsageError(o.names.crop +
                         ": each minimum must be below its maximum (a zero or negative volume "
                         "holds no points)");
    detector.setCropBox(Eigen::Vector3d(c[0], c[1], c[2]).cast<float>(),
                        Eigen::Vector3d(c[3], c[4], c[5]).cast<float>());
  }
  if (o.nms_overlap) detector.setNmsOverlap(*o.nms_overlap);
  if (o.nms_measure) detector.setNmsMeasure(*o.nms_measure);
  for (const auto& [class_name, search] : o.score_search) {
    if (!loaded.count(class_name))
      throw UsageError(o.names.score_search + ": no model of class '" + class_name + "'");
    try {
      detector.setScoreSearch(class_name, search);
    } catch (const std::invalid_argument& e) {
      throw UsageError(o.names.score_search + ": " + e.what());
    }
  }
  if (o.threshold)
    for (const Model& m : models)
      detector.setScoreThreshold(m.metadata.class_name, static_cast<float>(*o.threshold));
}

}  // namespace app
}  // namespace pcl_vote3deep
