// KittiDatasetWriter: atomic writes of KITTI-layout frames.
#include "pcl_vote3deep/simulation/kitti_dataset_writer.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <thread>

#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

namespace fs = std::filesystem;

namespace {
std::string uniqueSuffix() {
  static std::atomic<unsigned long long> counter{0};
  std::ostringstream s;
  s << ".tmp." << std::hash<std::thread::id>()(std::this_thread::get_id()) % 1000000 << "."
    << counter.fetch_add(1) << ".partial";  // no reader lists *.partial as a frame
  return s.str();
}

void renameInto(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(path, "KittiDatasetWriter: cannot rename the temporary file into place");
  }
}
}  // namespace

KittiDatasetWriter::KittiDatasetWriter(const std::string& out_dir, const KittiCalibration& calib)
    : dir_(out_dir), calib_(calib) {
  for (const char* sub : {"velodyne", "label_2", "calib", "ImageSets"}) {
    std::error_code ec;
    fs::create_directories(fs::path(dir_) / sub, ec);
    if (ec || !fs::is_directory(fs::path(dir_) / sub))
      throw IoError((fs::path(dir_) / sub).string(), "KittiDatasetWriter: cannot create directory");
  }
}

std::string KittiDatasetWriter::frameId(int index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06d", index);
  return buf;
}
std::string KittiDatasetWriter::velodynePath(int i) const {
  return (fs::path(dir_) / "velodyne" / (frameId(i) + ".bin")).string();
}
std::string KittiDatasetWriter::labelPath(int i) const {
  return (fs::path(dir_) / "label_2" / (frameId(i) + ".txt")).string();
}
std::string KittiDatasetWriter::calibPath(int i) const {
  return (fs::path(dir_) / "calib" / (frameId(i) + ".txt")).string();
}

FrameState KittiDatasetWriter::frameState(int i) const {
  std::error_code ec;
  if (!fs::is_regular_file(velodynePath(i), ec) || !fs::is_regular_file(labelPath(i), ec) ||
      !fs::is_regular_file(calibPath(i), ec))
    return FrameState::kMissing;
  const std::uintmax_t size = fs::file_size(velodynePath(i), ec);
  if (ec || size % 16 != 0) return FrameState::kDamaged;
  const auto rec = recorded_points_.find(i);
  if (rec != recorded_points_.end() && size != 16 * rec->second) return FrameState::kDamaged;
  try {
    readKittiLabels(labelPath(i));
    KittiCalibration::load(calibPath(i));
  } catch (const IoError&) {
    return FrameState::kDamaged;
  }
  return FrameState::kComplete;
}

bool KittiDatasetWriter::isFrameComplete(int i) const {
  return frameState(i) == FrameState::kComplete;
}

std::string KittiDatasetWriter::manifestPath() const {
  return (fs::path(dir_) / kManifestName).string();
}

namespace {
/// Frame files (not temporaries) in the KITTI sub-folders.
std::vector<fs::path> frameFiles(const std::string& dir) {
  std::vector<fs::path> out;
  for (const auto& [sub, ext] : {std::pair<const char*, const char*>{"velodyne", ".bin"},
                                 {"label_2", ".txt"},
                                 {"calib", ".txt"},
                                 {"ImageSets", ".txt"}}) {
    std::error_code ec;
    for (fs::directory_iterator it(fs::path(dir) / sub, ec), end; !ec && it != end;
         it.increment(ec))
      if (it->is_regular_file() && it->path().extension() == ext &&
          it->path().filename().string().find(".tmp.") == std::string::npos)
        out.push_back(it->path());
  }
  return out;
}

std::string firstDifference(const nlohmann::json& old_settings, const nlohmann::json& settings) {
  const nlohmann::json patch = nlohmann::json::diff(old_settings, settings);
  if (patch.empty()) return "";
  const std::string path = patch[0].value("path", std::string("/"));
  std::string was = "(absent)", now = "(absent)";
  try {
    const nlohmann::json::json_pointer ptr(path);
    if (old_settings.contains(ptr)) was = old_settings.at(ptr).dump();
    if (settings.contains(ptr)) now = settings.at(ptr).dump();
  } catch (const nlohmann::json::exception&) {
  }
  return path + " was " + was.substr(0, 60) + ", now " + now.substr(0, 60);
}
}  // namespace

void KittiDatasetWriter::claimFolder(const std::string& settings_text, bool overwrite) const {
  const nlohmann::json settings = nlohmann::json::parse(settings_text);  // the caller's JSON
  const std::string manifest = manifestPath();
  std::error_code ec;
  nlohmann::json old;
  bool matches = false;
  if (fs::exists(manifest, ec)) {
    std::string problem;
    try {
      old = nlohmann::json::parse(readWholeFile(manifest, 64 << 20));
      if (!old.is_object() || !old.contains("settings"))
        problem = "is not a data set manifest (no \"settings\")";
    } catch (const nlohmann::json::exception& e) {
      problem = std::string("is not valid JSON: ") + e.what();
    }
    if (problem.empty()) {
      const std::string diff = firstDifference(old["settings"], settings);
      matches = diff.empty();
      if (!matches) problem = "records other settings than this run's (" + diff + ")";
    }
    if (!matches && !overwrite)
      throw IoError(manifest, problem +
                                  "; refusing to mix frames: overwrite (--overwrite) "
                                  "to regenerate, or choose another output folder");
  } else {
    const std::size_t n = frameFiles(dir_).size();
    if (n > 0 && !overwrite)
      throw IoError(dir_, "holds " + std::to_string(n) + " frame files but no manifest " +
                              std::string(kManifestName) +
                              " (not written by this simulator: real KITTI?); refusing to mix "
                              "frames: overwrite (--overwrite) to replace them, or choose an "
                              "empty folder");
  }
  recorded_points_.clear();
  if (matches) {
    if (old.contains("frame_points") && old["frame_points"].is_object())
      for (const auto& [id, n] : old["frame_points"].items())
        if (n.is_number_unsigned())
          recorded_points_[std::atoi(id.c_str())] = n.get<std::uint64_t>();
  } else {
    for (const fs::path& f : frameFiles(dir_)) fs::remove(f, ec);
  }
  settings_ = settings.dump();
  nlohmann::json m;
  m["format"] = "vote3deep-dataset";
  m["settings"] = settings;
  nlohmann::json pts = nlohmann::json::object();
  for (const auto& [i, n] : recorded_points_) pts[frameId(i)] = n;
  m["frame_points"] = pts;
  writeFileAtomically(manifest, m.dump(2) + "\n");
}

void KittiDatasetWriter::recordFramePoints(int num_frames) const {
  if (settings_.empty()) return;
  nlohmann::json m;
  m["format"] = "vote3deep-dataset";
  m["settings"] = nlohmann::json::parse(settings_);
  nlohmann::json pts = nlohmann::json::object();
  recorded_points_.clear();
  for (int i = 0; i < num_frames; ++i) {
    std::error_code ec;
    if (frameState(i) != FrameState::kComplete) continue;
    const std::uintmax_t size = fs::file_size(velodynePath(i), ec);
    if (!ec) {
      pts[frameId(i)] = static_cast<std::uint64_t>(size / 16);
      recorded_points_[i] = size / 16;
    }
  }
  m["frame_points"] = pts;
  writeFileAtomically(manifestPath(), m.dump(2) + "\n");
}

std::size_t KittiDatasetWriter::removeTemporaryFiles() const {
  std::size_t n = 0;
  for (const char* sub : {"velodyne", "label_2", "calib", "ImageSets"}) {
    std::error_code ec;
    for (fs::directory_iterator it(fs::path(dir_) / sub, ec), end; !ec && it != end;
         it.increment(ec)) {
      if (it->is_regular_file() &&
          it->path().filename().string().find(".tmp.") != std::string::npos) {
        std::error_code rm;
        if (fs::remove(it->path(), rm)) ++n;
      }
    }
  }
  return n;
}

void KittiDatasetWriter::writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + uniqueSuffix();
  try {
    writeWholeFile(tmp, text);  // checked after close
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  renameInto(tmp, path);
}

namespace {
/// Writes path through a temporary file: `write` fills the temporary, which then replaces path.
/// A write that fails (a full disk) removes the temporary, so failed frames leave nothing behind,
/// and the error names the frame.
template <typename Write>
void writeThroughTemporary(const std::string& path, int frame, Write&& write) {
  const std::string tmp = path + uniqueSuffix();
  try {
    write(tmp);
  } catch (const IoError& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(
        path, "frame " + KittiDatasetWriter::frameId(frame) + " could not be written: " + e.what());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  renameInto(tmp, path);
}
}  // namespace

void KittiDatasetWriter::writeFrame(int i, const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                    const std::vector<KittiObject>& labels,
                                    const KittiCalibration* calib) const {
  // Order: cloud, labels, calib -- the calib file appearing last marks the frame complete, and
  // each file appears only whole (rename is atomic within a file system).
  writeThroughTemporary(velodynePath(i), i,
                        [&](const std::string& tmp) { saveVelodyneBin(tmp, cloud); });
  writeThroughTemporary(labelPath(i), i,
                        [&](const std::string& tmp) { writeKittiLabels(tmp, labels); });
  writeThroughTemporary(calibPath(i), i,
                        [&](const std::string& tmp) { (calib ? *calib : calib_).save(tmp); });
}

void KittiDatasetWriter::writeImageSets(int n, double train_fraction, std::uint64_t seed,
                                        const std::set<int>& missing) const {
  std::vector<int> ids(std::max(0, n));
  std::iota(ids.begin(), ids.end(), 0);
  SimRandom rng(seed, 0x53504C4954ull /* "SPLIT" */);
  for (int i = n - 1; i > 0; --i) std::swap(ids[i], ids[rng.uniformInt(0, i)]);
  const int n_train = static_cast<int>(std::lround(std::clamp(train_fraction, 0.0, 1.0) * n));
  std::vector<int> train(ids.begin(), ids.begin() + n_train), val(ids.begin() + n_train, ids.end());
  const auto is_missing = [&](int i) { return missing.count(i) > 0; };
  train.erase(std::remove_if(train.begin(), train.end(), is_missing), train.end());
  val.erase(std::remove_if(val.begin(), val.end(), is_missing), val.end());
  std::sort(train.begin(), train.end());
  std::sort(val.begin(), val.end());
  auto text = [](const std::vector<int>& v) {
    std::string s;
    for (int i : v) s += frameId(i) + "\n";
    return s;
  };
  writeFileAtomically((fs::path(dir_) / "ImageSets" / "train.txt").string(), text(train));
  writeFileAtomically((fs::path(dir_) / "ImageSets" / "val.txt").string(), text(val));
}

}  // namespace pcl_vote3deep
