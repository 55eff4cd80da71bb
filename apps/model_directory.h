// model_directory.h: loading a folder of model files (the apps' --models) and the refinement
// options that override the models' refinements (applied by detector_options.h).  Header-only, for
// the apps (vote3deep_detect, vote3deep_demo) and the ROS node.
#pragma once

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/kitti/default_refinement.h"

namespace pcl_vote3deep {
namespace app {

/// The best model of a vote3deep_train run folder (one holding best.v3dmodel, beside
/// last.v3dmodel and the checkpoint): DIR/best.v3dmodel; `path` itself for anything else.
inline std::string bestModelOfRunFolder(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path best = fs::path(path) / "best.v3dmodel";
  if (fs::is_directory(path, ec) && fs::is_regular_file(best, ec)) return best.string();
  return path;
}

/// The models a --models/-m path names: a model file; a vote3deep_train run folder (its best
/// model, bestModelOfRunFolder); or every *.v3dmodel in a folder whose class is in `classes`
/// (all if empty), sorted by file name.  A model whose file names no refinement gets its class's
/// default (refinementOrDefault: what the apps gave every model before files carried one).
/// Throws IoError if the path is neither a file nor a folder, ModelFileError for a bad model,
/// and UsageError if a wanted class has no model or two models share a class; `classes_option`
/// is how the front end spells the class list.
inline std::vector<Model> loadModelDirectory(const std::string& path,
                                             const std::set<std::string>& classes,
                                             const std::string& classes_option = "--classes") {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string dir = bestModelOfRunFolder(path);
  std::vector<std::string> files;
  if (fs::is_regular_file(dir, ec)) {
    files.push_back(dir);
  } else {
    if (!fs::is_directory(dir, ec)) throw IoError(dir, "neither a model file nor a model folder");
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".v3dmodel") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  std::vector<Model> out;
  std::set<std::string> found;
  for (const std::string& f : files) {
    Model m = loadModel(f);
    if (!classes.empty() && !classes.count(m.metadata.class_name)) continue;
    m.metadata.refinement = refinementOrDefault(m.metadata);
    if (!found.insert(m.metadata.class_name).second)
      throw UsageError(dir + ": two models for class " + m.metadata.class_name +
                       " (keep one per class)");
    out.push_back(std::move(m));
  }
  for (const std::string& c : classes)
    if (!found.count(c))
      throw UsageError(dir + ": no model for class '" + c + "' (" + classes_option + ")");
  if (out.empty()) throw IoError(dir, "no *.v3dmodel files");
  return out;
}

/// The refinement options' texts, as given.
struct RefinementOptions {
  std::string heading, centre, box;
};

/// Adds --refine-heading, --refine-centre and --refine-box to `opts`, parsed into `r`.  Without
/// them each class gets the refinement its model file asks for (the bundled models: the box fit
/// for cars, the centre refinement for pedestrians and cyclists, the principal-axis heading for
/// cyclists).
inline void addRefinementOptions(boost::program_options::options_description& opts,
                                 RefinementOptions& r) {
  namespace po = boost::program_options;
  opts.add_options()(
      "refine-heading", po::value(&r.heading),
      "classes whose headings are fitted to their points within their orientation bin, or "
      "'none' for the paper's bin headings; replaces the models' heading choices (the others "
      "keep their bins' headings, no principal-axis heading; default: the models'; "
      "docs/detection.md: heading refinement)")(
      "refine-centre", po::value(&r.centre),
      "classes whose centres are moved across the line of sight onto their points, or 'none' "
      "for the paper's score-cell centres (default: the models'; docs/detection.md: centre "
      "refinement)")(
      "refine-box", po::value(&r.box),
      "classes whose boxes (heading, size, centre) are fitted to the faces of them the sensor "
      "sees, with their model's size prior (KITTI's label sizes for Car, Pedestrian and Cyclist "
      "models without one), or 'none' (default: the models'; docs/detection.md: box fit)");
}

}  // namespace app
}  // namespace pcl_vote3deep
