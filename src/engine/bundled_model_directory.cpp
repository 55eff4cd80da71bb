#include "pcl_vote3deep/engine/bundled_model_directory.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "pcl_vote3deep/engine/model_file.h"

// Set by src/engine/CMakeLists.txt: the models' install location relative to the library's and
// the apps' install folders, the build folder, and the source tree's models.
#ifndef VOTE3DEEP_LIBDIR_TO_MODELS
#error "VOTE3DEEP_LIBDIR_TO_MODELS not defined"
#endif

namespace pcl_vote3deep {
namespace {

namespace fs = std::filesystem;

/// The file this function was loaded from: the shared library, or the program itself when the
/// library is linked statically (the dynamic loader names the main program "").
fs::path loadedObjectPath() {
  Dl_info info;
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&loadedObjectPath), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0')
    return fs::path(map->l_name);
  return fs::path("/proc/self/exe");
}

bool isWithin(const fs::path& path, const fs::path& folder) {
  const fs::path rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::string bundledModelDirectory() {
  if (const char* env = std::getenv("VOTE3DEEP_MODEL_DIR"); env != nullptr && env[0] != '\0')
    return env;
  std::error_code ec;
  const fs::path object = fs::canonical(loadedObjectPath(), ec);
  const fs::path from = object.parent_path();
  const fs::path installed = (from / VOTE3DEEP_LIBDIR_TO_MODELS).lexically_normal();
  if (!ec) {
    if (fs::is_directory(installed, ec)) return installed.string();
    const fs::path next_to_app = (from / VOTE3DEEP_BINDIR_TO_MODELS).lexically_normal();
    if (fs::is_directory(next_to_app, ec)) return next_to_app.string();
    const fs::path build_dir = fs::weakly_canonical(VOTE3DEEP_BUILD_DIR, ec);
    if (!ec && isWithin(object, build_dir) && fs::is_directory(VOTE3DEEP_SOURCE_MODEL_DIR, ec))
      return VOTE3DEEP_SOURCE_MODEL_DIR;
  }
  throw ModelFileError(installed.string(),
                       "bundled models not found (not installed next to the library, nor a build "
                       "tree); set VOTE3DEEP_MODEL_DIR to a folder of *.v3dmodel files");
}

}  // namespace pcl_vote3deep
