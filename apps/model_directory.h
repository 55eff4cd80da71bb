// model_directory.h: loading a folder of model files (the apps' --models).
// Header-only, for the apps (vote3deep_detect, vote3deep_demo).
#pragma once

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/engine/model_file.h"

namespace pcl_vote3deep {
namespace app {

/// Loads every *.v3dmodel in dir whose class is in `classes` (all if empty), sorted by file
/// name.  Throws IoError if dir is not a folder, ModelFileError for a bad model, and
/// UsageError if a wanted class has no model or two models share a class.
inline std::vector<Model> loadModelDirectory(const std::string& dir,
                                             const std::set<std::string>& classes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "model folder not found");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".v3dmodel") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<Model> out;
  std::set<std::string> found;
  for (const std::string& f : files) {
    Model m = loadModel(f);
    if (!classes.empty() && !classes.count(m.metadata.class_name)) continue;
    if (!found.insert(m.metadata.class_name).second)
      throw UsageError(dir + ": two models for class " + m.metadata.class_name +
                       " (keep one per class)");
    out.push_back(std::move(m));
  }
  for (const std::string& c : classes)
    if (!found.count(c)) throw UsageError(dir + ": no model for class '" + c + "' (--classes)");
  if (out.empty()) throw IoError(dir, "no *.v3dmodel files");
  return out;
}

/// Applies --refine-heading, --refine-centre and --refine-box (texts `heading`, `centre`, `box`)
/// to the detector.  A value the user gave (not the default) must name classes of the loaded
/// models, as --classes must: "car" or "Truck" is a usage error, not a silent "none".
template <typename Detector>
void applyRefinementOptions(Detector& detector, const boost::program_options::variables_map& vm,
                            const std::string& heading, const std::string& centre,
                            const std::string& box, const std::vector<Model>& models) {
  std::set<std::string> loaded;
  for (const Model& m : models) loaded.insert(m.metadata.class_name);
  detector.setHeadingRefinement(parseRefinedClasses(
      "--refine-heading", heading, vm["refine-heading"].defaulted() ? nullptr : &loaded));
  detector.setCentreRefinement(parseRefinedClasses(
      "--refine-centre", centre, vm["refine-centre"].defaulted() ? nullptr : &loaded));
  detector.setBoxFit(
      parseRefinedClasses("--refine-box", box, vm["refine-box"].defaulted() ? nullptr : &loaded));
}

}  // namespace app
}  // namespace pcl_vote3deep
