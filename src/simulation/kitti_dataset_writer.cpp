// KittiDatasetWriter: atomic writes of KITTI-layout frames.
#include "pcl_vote3deep/simulation/kitti_dataset_writer.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <thread>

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

bool KittiDatasetWriter::isFrameComplete(int i) const {
  return fs::is_regular_file(velodynePath(i)) && fs::is_regular_file(labelPath(i)) &&
         fs::is_regular_file(calibPath(i));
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
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp, "KittiDatasetWriter: cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw IoError(tmp, "KittiDatasetWriter: write failed");
  }
  renameInto(tmp, path);
}

void KittiDatasetWriter::writeFrame(int i, const pcl::PointCloud<pcl::PointXYZI>& cloud,
                                    const std::vector<KittiObject>& labels,
                                    const KittiCalibration* calib) const {
  // Order: cloud, labels, calib -- the calib file appearing last marks the frame complete, and
  // each file appears only whole (rename is atomic within a file system).
  {
    const std::string path = velodynePath(i);
    const std::string tmp = path + uniqueSuffix();
    saveVelodyneBin(tmp, cloud);
    renameInto(tmp, path);
  }
  {
    const std::string path = labelPath(i);
    const std::string tmp = path + uniqueSuffix();
    writeKittiLabels(tmp, labels);
    renameInto(tmp, path);
  }
  {
    const std::string path = calibPath(i);
    const std::string tmp = path + uniqueSuffix();
    (calib ? *calib : calib_).save(tmp);
    renameInto(tmp, path);
  }
}

void KittiDatasetWriter::writeImageSets(int n, double train_fraction, std::uint64_t seed) const {
  std::vector<int> ids(std::max(0, n));
  std::iota(ids.begin(), ids.end(), 0);
  SimRandom rng(seed, 0x53504C4954ull /* "SPLIT" */);
  for (int i = n - 1; i > 0; --i) std::swap(ids[i], ids[rng.uniformInt(0, i)]);
  const int n_train = static_cast<int>(std::lround(std::clamp(train_fraction, 0.0, 1.0) * n));
  std::vector<int> train(ids.begin(), ids.begin() + n_train), val(ids.begin() + n_train, ids.end());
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
