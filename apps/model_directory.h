// model_directory.h: where the apps find model files, and loading a folder of them.
// Header-only, for the apps (vote3deep_detect, vote3deep_demo).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app_common.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/io/kitti_calibration.h"

#ifndef VOTE3DEEP_SOURCE_MODEL_DIR
#define VOTE3DEEP_SOURCE_MODEL_DIR ""
#endif

namespace pcl_vote3deep {
namespace app {

/// The bundled models: $VOTE3DEEP_MODEL_DIR if set, else <prefix>/share/pcl_vote3deep/models
/// next to an installed app, else the source tree's data/models.
inline std::string defaultModelDirectory(const char* argv0) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("VOTE3DEEP_MODEL_DIR")) return env;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::path(argv0);
  const fs::path installed = exe.parent_path().parent_path() / "share" / "pcl_vote3deep" / "models";
  if (fs::is_directory(installed, ec)) return installed.string();
  return VOTE3DEEP_SOURCE_MODEL_DIR;
}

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

/// KITTI's axis convention without a calibration: camera x = -sensor y, y = -z, z = x (the
/// rotation part of a typical Tr_velo_to_cam), so result lines of uncalibrated clouds are still
/// in KITTI's camera-style frame.
inline KittiCalibration axisSwapCalibration() {
  KittiCalibration c;
  c.Tr_velo_to_cam.setZero();
  c.Tr_velo_to_cam(0, 1) = -1;
  c.Tr_velo_to_cam(1, 2) = -1;
  c.Tr_velo_to_cam(2, 0) = 1;
  c.R0_rect.setIdentity();
  return c;
}

}  // namespace app
}  // namespace pcl_vote3deep
