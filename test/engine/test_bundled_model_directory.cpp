// bundledModelDirectory(): the environment override, and the source tree's models for a library
// in the build tree (the installed and unpacked cases: install_tree_header_examples and
// deb_package in test/install).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "pcl_vote3deep/engine/bundled_model_directory.h"

namespace {

/// Sets (or unsets) VOTE3DEEP_MODEL_DIR for one test and restores it afterwards.
class ModelDirEnv {
 public:
  explicit ModelDirEnv(const char* value) {
    if (const char* old = std::getenv(kName)) old_ = std::string(old);
    if (value != nullptr)
      setenv(kName, value, 1);
    else
      unsetenv(kName);
  }
  ~ModelDirEnv() {
    if (old_)
      setenv(kName, old_->c_str(), 1);
    else
      unsetenv(kName);
  }

 private:
  static constexpr const char* kName = "VOTE3DEEP_MODEL_DIR";
  std::optional<std::string> old_;
};

const std::filesystem::path kSourceModels = std::filesystem::path(VOTE3DEEP_DATA_DIR) / "models";

}  // namespace

TEST(BundledModelDirectory, EnvironmentOverrideIsReturnedAsGiven) {
  ModelDirEnv env("/nonexistent/my models");
  EXPECT_EQ(pcl_vote3deep::bundledModelDirectory(), "/nonexistent/my models");
}

TEST(BundledModelDirectory, BuildTreeLibraryFindsTheSourceTreeModels) {
  ModelDirEnv env(nullptr);
  const std::string dir = pcl_vote3deep::bundledModelDirectory();
  EXPECT_TRUE(std::filesystem::equivalent(dir, kSourceModels)) << dir;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "car.v3dmodel")) << dir;
}

TEST(BundledModelDirectory, EmptyEnvironmentValueIsIgnored) {
  ModelDirEnv env("");
  EXPECT_TRUE(std::filesystem::equivalent(pcl_vote3deep::bundledModelDirectory(), kSourceModels));
}
