// Shared by the test suites: a fresh scratch folder in the build tree (kept after the test, so
// its outputs can be inspected).
#pragma once

#include <filesystem>
#include <string>

namespace pcl_vote3deep {
namespace test {

/// <build>/test_tmp/<name>, emptied and created.
inline std::filesystem::path freshTestDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(VOTE3DEEP_BINARY_DIR) / "test_tmp" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace test
}  // namespace pcl_vote3deep
