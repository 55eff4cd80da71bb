#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/io_test_support.h"
#include "pcl_vote3deep/io/file_io.h"

using namespace pcl_vote3deep;
using pcl_vote3deep::test::TempDir;

namespace {

// Reference: std::getline, one trailing '\r' dropped, lines of spaces and tabs skipped.
std::vector<TextLine> getlineReference(const std::string& text) {
  std::vector<TextLine> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    out.push_back({number, line});
  }
  return out;
}

}  // namespace

TEST(FileIo, TextLinesMatchGetlineOnRandomText) {
  TempDir dir;
  std::mt19937 rng(11);
  const char alphabet[] = {'a', 'Z', '7', ' ', '\t', '\r', '\n', '\n', ':', '-'};
  std::uniform_int_distribution<int> pick(0, sizeof(alphabet) - 1), length(0, 200);
  for (int trial = 0; trial < 300; ++trial) {
    std::string text;
    const int n = length(rng);
    for (int i = 0; i < n; ++i) text += alphabet[pick(rng)];
    const std::string path = dir.file("t.txt");
    test::writeText(path, text);
    const auto got = readTextLines(path, 1000, "test file");
    const auto want = getlineReference(text);
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].number, want[i].number) << "trial " << trial;
      EXPECT_EQ(got[i].text, want[i].text) << "trial " << trial;
    }
  }
}

TEST(FileIo, TextLinesRefuseLargeAndMissingFiles) {
  TempDir dir;
  const std::string path = dir.file("big.txt");
  test::writeText(path, std::string(101, 'x'));
  EXPECT_EQ(readTextLines(path, 101, "id list").size(), 1u);
  test::expectIoError([&] { readTextLines(path, 100, "id list"); },
                      {"big.txt", "id list is larger than 100 bytes"});
  test::expectIoError([&] { readTextLines(dir.file("none.txt"), 100, "id list"); },
                      {"none.txt", "does not exist"});
  test::expectIoError([&] { readTextLines(dir.path().string(), 100, "id list"); }, {"directory"});
}
