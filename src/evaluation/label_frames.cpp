// Reading label folders for the evaluator (see label_frames.h).
#include "pcl_vote3deep/evaluation/label_frames.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pcl_vote3deep {

namespace fs = std::filesystem;

std::vector<std::string> listLabelIds(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "not a directory");
  std::vector<std::string> ids;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    if (entry.path().extension() == ".txt") ids.push_back(entry.path().stem().string());
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<std::string> readIdList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open id list");
  std::vector<std::string> ids;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ss(line);
    std::string id, extra;
    if (!(ss >> id)) continue;
    if (ss >> extra)
      throw IoError(path, "expected one frame id per line, found '" + line + "'", line_no);
    ids.push_back(id);
  }
  return ids;
}

std::vector<FrameLabels> loadLabelFrames(const std::string& dir,
                                         const std::vector<std::string>& ids,
                                         MissingLabelFile missing, std::size_t* files_found) {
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
      f.objects = readKittiLabels(path);
      if (files_found) ++*files_found;
    } else if (missing == MissingLabelFile::kError) {
      throw IoError(path, "label file missing for frame " + id);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace pcl_vote3deep
