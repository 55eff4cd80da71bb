// error_text_test_support.h: what a refusal says, for tests that check messages.
#pragma once

#include <string>

namespace pcl_vote3deep {
namespace test {

/// The what() of the E that f() throws, or "(no error)" when it throws none.
template <typename E, typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

/// Whether s contains needle.
inline bool has(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

}  // namespace test
}  // namespace pcl_vote3deep
