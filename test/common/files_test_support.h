// Shared by the test suites: a file's whole content as a string, and a string as a whole file
// (binary, replacing what was there) -- the one home of these helpers.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pcl_vote3deep {
namespace test {

/// The bytes of the file at `p` ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Writes `text` as the whole file at `p`.
inline void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
}

}  // namespace test
}  // namespace pcl_vote3deep
