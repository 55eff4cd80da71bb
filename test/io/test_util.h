// Helpers for the io tests: file writing, the sample folder, IoError checks; scratch folders
// (TempDir) come from common/test_dirs.h.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/test_dirs.h"
#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep::test {

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

inline std::string sampleDir() { return std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample"; }

/// Runs f and checks that it throws IoError whose message contains every needle.
template <typename F>
void expectIoError(F&& f, std::initializer_list<std::string> needles) {
  try {
    f();
    ADD_FAILURE() << "expected an IoError";
  } catch (const IoError& e) {
    const std::string msg = e.what();
    for (const auto& n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << msg << " lacks " << n;
  }
}

}  // namespace pcl_vote3deep::test
