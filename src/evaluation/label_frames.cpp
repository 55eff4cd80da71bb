// Reading label folders for the evaluator (see label_frames.h).
#include "pcl_vote3deep/evaluation/label_frames.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "pcl_vote3deep/io/file_io.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;

std::vector<std::string> listLabelIds(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "not a directory");
  std::vector<std::string> ids;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& entry = *it;
    std::error_code sec;
    if (!fs::is_regular_file(entry.status(sec))) continue;  // links to nothing: no label file
    if (entry.path().extension() == ".txt") ids.push_back(entry.path().stem().string());
  }
  if (ec) throw IoError(dir, "cannot list directory: " + ec.message());
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<std::string> readIdList(const std::string& path) {
  // An id list holds frame ids, one a line: 64 MiB holds millions of them.
  constexpr std::uint64_t kMaxIdListBytes = 64 << 20;
  std::vector<std::string> ids;
  std::map<std::string, int> first_line;
  for (const TextLine& l : readTextLines(path, kMaxIdListBytes, "id list")) {
    const std::string& line = l.text;
    const int line_no = l.number;
    std::istringstream ss(line);
    std::string id, extra;
    if (!(ss >> id)) continue;
    if (ss >> extra)
      throw IoError(path, "expected one frame id per line, found '" + line + "'", line_no);
    const auto [at, fresh] = first_line.emplace(id, line_no);
    if (!fresh)
      throw IoError(path,
                    "frame '" + id + "' is listed twice (first on line " +
                        std::to_string(at->second) + "): it would count twice",
                    line_no);
    ids.push_back(id);
  }
  return ids;
}

namespace {
std::vector<FrameLabels> loadFrames(const std::string& dir, const std::vector<std::string>& ids,
                                    MissingLabelFile missing, std::size_t* files_found,
                                    std::vector<KittiObject> (*read)(const std::string&)) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "not a directory");
  std::vector<FrameLabels> frames;
  frames.reserve(ids.size());
  if (files_found) *files_found = 0;
  for (const std::string& id : ids) {
    FrameLabels f;
    f.id = id;
    const std::string path = (fs::path(dir) / (id + ".txt")).string();
    if (fs::exists(path, ec)) {
      f.objects = read(path);
      if (files_found) ++*files_found;
    } else if (missing == MissingLabelFile::kError) {
      throw IoError(path, "label file missing for frame " + id);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace

std::vector<FrameLabels> loadLabelFrames(const std::string& dir,
                                         const std::vector<std::string>& ids,
                                         MissingLabelFile missing, std::size_t* files_found) {
  return loadFrames(dir, ids, missing, files_found, &readKittiLabels);
}

std::vector<FrameLabels> loadResultFrames(const std::string& dir,
                                          const std::vector<std::string>& ids,
                                          std::size_t* files_found) {
  return loadFrames(dir, ids, MissingLabelFile::kEmpty, files_found, &readKittiResults);
}

}  // namespace pcl_vote3deep
