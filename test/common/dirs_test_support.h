// Shared by the test suites: the one home of a test's scratch folders, all in the build tree
// under test_tmp/ -- freshTestDir(name), kept after the test so its outputs can be inspected,
// and TempDir, named after the running test and removed when it goes away.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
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

/// A fresh scratch folder, <build>/test_tmp/tmp_<Suite>.<Test>_<k> (the k-th of the running
/// test), removed when the object goes away.  ctest runs each test in its own process, so names
/// never collide and do not depend on which tests ran before.
class TempDir {
 public:
  TempDir() : path_(freshTestDir(scratchName())) {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  static std::string scratchName() {
    static int count = 0;
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
    std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests
    return "tmp_" + name + "_" + std::to_string(count++);
  }

  std::filesystem::path path_;
};

}  // namespace test
}  // namespace pcl_vote3deep
