// Helpers for the io tests: the sample folder and IoError checks; scratch folders (TempDir) and
// file writing (writeText) come from common/.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/dirs_test_support.h"
#include "common/files_test_support.h"
#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep::test {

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
