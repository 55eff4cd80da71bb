#include "pcl_vote3deep/training/training_set.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include "pcl_vote3deep/io/io_error.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/frame_source.h"
#include "pcl_vote3deep/kitti/kitti_benchmark.h"
#include "pcl_vote3deep/kitti/kitti_box.h"
#include "pcl_vote3deep/training/dont_care_regions.h"

namespace pcl_vote3deep {

void loadTrainingCloud(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  try {
    loadPointCloud(path, cloud);
  } catch (const std::exception& e) {
    throw TrainingDataError(e.what());
  }
  if (cloud.empty()) throw TrainingDataError(path + ": point cloud is empty");
}

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string neutralType(const std::string& class_name) {
  const std::string c = lower(class_name);
  if (c == "car") return kittiNeutralClassName(KittiClass::kCar);
  if (c == "pedestrian") return kittiNeutralClassName(KittiClass::kPedestrian);
  return "";
}
}  // namespace

std::size_t TrainingSet::objectCount() const {
  std::size_t n = 0;
  for (const TrainingFrame& f : frames_) n += f.objects.size();
  return n;
}

TrainingSet TrainingSet::load(const std::vector<DataFolder>& folders, const std::string& class_name,
                              const std::optional<std::vector<std::string>>& ids,
                              const std::string& what) {
  namespace fs = std::filesystem;
  TrainingSet set;
  set.folders_ = folders;
  set.class_name_ = class_name;
  set.ids_ = ids;
  if (folders.empty()) throw TrainingDataError(what + " set: no data folders given");
  const std::string cls = lower(class_name), neutral = lower(neutralType(class_name));
  std::set<std::string> wanted, seen;
  if (ids) wanted.insert(ids->begin(), ids->end());
  for (std::size_t fi = 0; fi < folders.size(); ++fi) {
    const DataFolder& df = folders[fi];
    if (!(df.weight > 0.0) || !std::isfinite(df.weight))
      throw TrainingDataError(df.path + ": sampling weight must be a positive number");
    if (!fs::is_directory(df.path))
      throw TrainingDataError(df.path + ": " + what + " data folder does not exist");
    std::unique_ptr<FrameSource> src;
    try {
      src = std::make_unique<FrameSource>(df.path);
    } catch (const std::exception& e) {
      throw TrainingDataError(std::string(e.what()));
    }
    if (!src->isKittiLayout())
      throw TrainingDataError(df.path +
                              ": not a KITTI-layout folder (needs velodyne/, label_2/, calib/)");
    for (std::size_t k = 0; k < src->ids().size(); ++k) {
      const std::string& id = src->ids()[k];
      if (ids && !wanted.count(id)) continue;
      seen.insert(id);
      TrainingFrame f;
      f.folder = static_cast<int>(fi);
      f.id = id;
      f.weight = df.weight;
      f.cloud_path = src->cloudPath(id);
      f.label_path = src->labelPath(id);
      const std::string calib_path = src->calibPath(id);
      if (!fs::is_regular_file(f.label_path))
        throw TrainingDataError(f.label_path + ": label file missing for frame " + id);
      if (!fs::is_regular_file(calib_path))
        throw TrainingDataError(calib_path + ": calibration file missing for frame " + id);
      try {
        f.labels = readKittiLabels(f.label_path);
        f.calibration = KittiCalibration::load(calib_path);
      } catch (const std::exception& e) {
        throw TrainingDataError(e.what());
      }
      for (std::size_t li = 0; li < f.labels.size(); ++li) {
        const KittiObject& o = f.labels[li];
        const std::string t = lower(o.type);
        if (t != cls && (neutral.empty() || t != neutral)) continue;
        const OrientedBox box = sensorBoxFromLabel(o, f.calibration);
        if (t == cls) {
          f.objects.push_back(box);
          f.object_lines.push_back(static_cast<int>(li) + 1);
        } else {
          f.neutral.push_back(box);
        }
      }
      f.dont_care = dontCareRegions(f.labels);
      set.frames_.push_back(std::move(f));
    }
    // Label files without a cloud: frames the folder lists nowhere else, dropped; the caller
    // names them (missingClouds).
    const std::set<std::string> listed(src->ids().begin(), src->ids().end());
    std::vector<std::string> orphans;
    std::error_code ec;
    for (fs::directory_iterator it(fs::path(df.path) / "label_2", ec), end; !ec && it != end;
         it.increment(ec)) {
      const fs::path& p = it->path();
      if (p.extension() != ".txt" || listed.count(p.stem().string())) continue;
      if (ids && !wanted.count(p.stem().string())) continue;
      orphans.push_back(p.string());
    }
    std::sort(orphans.begin(), orphans.end());
    set.missing_clouds_.insert(set.missing_clouds_.end(), orphans.begin(), orphans.end());
  }
  if (ids)
    for (const std::string& id : wanted)
      if (!seen.count(id))
        throw TrainingDataError(what + " id list: frame '" + id + "' is in no data folder");
  if (set.frames_.empty()) throw TrainingDataError(what + " set is empty: no frames");
  return set;
}

std::vector<DataFolder> parseDataFolders(const std::string& spec) {
  std::vector<DataFolder> out;
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    std::string item = spec.substr(start, end - start);
    if (item.empty()) throw std::invalid_argument("empty data folder in '" + spec + "'");
    DataFolder df;
    const std::size_t colon = item.rfind(':');
    if (colon != std::string::npos) {
      const std::string w = item.substr(colon + 1);
      char* e = nullptr;
      const double v = std::strtod(w.c_str(), &e);
      if (w.empty() || *e != '\0' || !(v > 0.0) || !std::isfinite(v))
        throw std::invalid_argument("bad sampling weight '" + w + "' in '" + item +
                                    "' (a positive number)");
      df.weight = v;
      item = item.substr(0, colon);
    }
    if (item.empty()) throw std::invalid_argument("empty data folder in '" + spec + "'");
    df.path = item;
    out.push_back(df);
    start = end + 1;
  }
  return out;
}

}  // namespace pcl_vote3deep
