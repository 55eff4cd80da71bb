#include "pcl_vote3deep/kitti/frame_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "pcl_vote3deep/io/file_io.h"

namespace fs = std::filesystem;

namespace pcl_vote3deep {

namespace {
bool isCloudFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".bin" || ext == ".pcd" || ext == ".ply";
}
}  // namespace

FrameSource::FrameSource(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    const std::string reason = missingPathReason(dir);
    throw IoError(dir,
                  reason.empty() || reason == "does not exist" ? "is not a directory" : reason);
  }
  fs::path cloud_dir = dir;
  if (fs::is_directory(fs::path(dir) / "velodyne", ec)) {
    kitti_ = true;
    cloud_dir = fs::path(dir) / "velodyne";
  }
  std::vector<std::pair<std::string, std::string>> found;
  std::set<std::string> seen;
  fs::directory_iterator it(cloud_dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& entry = *it;
    std::error_code sec;
    const bool regular = fs::is_regular_file(entry.status(sec));
    if (sec) {
      // A link loop (any name) or a dangling link named like a cloud: named, not fatal.
      const std::string reason = missingPathReason(entry.path().string());
      if (reason == "is a symbolic link loop" || (!reason.empty() && isCloudFile(entry.path())))
        unreadable_.push_back({entry.path().string(), reason});
      continue;
    }
    if (!regular || !isCloudFile(entry.path())) continue;
    const std::string id = entry.path().stem().string();
    if (!seen.insert(id).second)
      throw IoError(entry.path().string(), "frame id '" + id + "' appears twice in " +
                                               cloud_dir.string() + " (several extensions)");
    found.emplace_back(id, entry.path().string());
  }
  if (ec) throw IoError(cloud_dir.string(), "cannot list directory: " + ec.message());
  std::sort(unreadable_.begin(), unreadable_.end(),
            [](const UnreadableEntry& a, const UnreadableEntry& b) { return a.path < b.path; });
  if (found.empty())
    throw IoError(cloud_dir.string(),
                  "holds no point clouds (.bin, .pcd or .ply)" +
                      (unreadable_.empty() ? std::string()
                                           : ", only " + std::to_string(unreadable_.size()) +
                                                 " unreadable entries (" + unreadable_[0].path +
                                                 " " + unreadable_[0].message + ", ...)"));
  std::sort(found.begin(), found.end());
  for (auto& f : found) {
    ids_.push_back(f.first);
    cloud_paths_.push_back(f.second);
  }
}

std::vector<std::string> FrameSource::splitIds(const std::string& split) const {
  fs::path p = split;
  std::error_code ec;
  if (!fs::exists(p, ec)) p = fs::path(dir_) / "ImageSets" / (split + ".txt");
  // A split lists frame ids, one a line: 64 MiB holds millions of them.
  constexpr std::uint64_t kMaxSplitBytes = 64 << 20;
  std::vector<std::string> out;
  std::map<std::string, int> first_line;
  for (const TextLine& l : readTextLines(p.string(), kMaxSplitBytes, "split file")) {
    std::string id = l.text;
    const int line = l.number;
    id.erase(0, id.find_first_not_of(" \t"));
    id.erase(id.find_last_not_of(" \t") + 1);
    if (!std::binary_search(ids_.begin(), ids_.end(), id))
      throw IoError(p.string(), "frame '" + id + "' has no point cloud in " + dir_, line);
    const auto [at, fresh] = first_line.emplace(id, line);
    if (!fresh)
      throw IoError(p.string(),
                    "frame '" + id + "' is listed twice (first on line " +
                        std::to_string(at->second) + "): it would count twice",
                    line);
    out.push_back(id);
  }
  return out;
}

std::string FrameSource::cloudPath(const std::string& id) const {
  auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  if (it == ids_.end() || *it != id) throw IoError(dir_, "no frame with id '" + id + "'");
  return cloud_paths_[static_cast<std::size_t>(it - ids_.begin())];
}

std::string FrameSource::labelPath(const std::string& id) const {
  return kitti_ ? (fs::path(dir_) / "label_2" / (id + ".txt")).string() : std::string();
}

std::string FrameSource::calibPath(const std::string& id) const {
  return kitti_ ? (fs::path(dir_) / "calib" / (id + ".txt")).string() : std::string();
}

CloudLoadStats FrameSource::loadCloud(const std::string& id,
                                      pcl::PointCloud<pcl::PointXYZI>& cloud) const {
  return loadPointCloud(cloudPath(id), cloud);
}

std::optional<std::vector<KittiObject>> FrameSource::loadLabels(const std::string& id) const {
  const std::string p = labelPath(id);
  std::error_code ec;
  if (p.empty() || !fs::exists(p, ec)) return std::nullopt;
  return readKittiLabels(p);
}

std::optional<KittiCalibration> FrameSource::loadCalibration(const std::string& id) const {
  const std::string p = calibPath(id);
  std::error_code ec;
  if (p.empty() || !fs::exists(p, ec)) return std::nullopt;
  return KittiCalibration::load(p);
}

}  // namespace pcl_vote3deep
