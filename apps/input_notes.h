// input_notes.h: what the apps that detect (vote3deep_detect, _demo) tell the user about their
// input once per run: the intensity scale auto chose (intensityScaleNote, naming the option that
// fixes it) and the input checks' warnings (detection/input_check.h: most points outside the
// crop volume, the ground far from where the crop puts it, a constant intensity).  Header-only.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <set>
#include <string>

#include "app_common.h"
#include "pcl_vote3deep/detection/input_check.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/io/point_cloud_io.h"

namespace pcl_vote3deep {
namespace app {

/// Each note and each kind of warning once per run, naming the first file it concerns.
class InputNotes {
 public:
  /// Before detecting on `cloud` (the points of `indices`, if given) with `detector`'s crop
  /// volume: the input checks' warnings.  `has_intensity` false (an --intensity-constant cloud)
  /// skips the constant-intensity warning: the constant was asked for.
  void check(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& cloud,
             const pcl::Indices* indices, const Vote3DeepDetector<pcl::PointXYZI>& detector,
             bool has_intensity) {
    Eigen::Vector3f lo, hi;
    detector.getCropBox(lo, hi);
    for (const InputWarning& w : inputWarnings(checkInput(cloud, indices, lo, hi))) {
      if (!has_intensity && w.kind == InputWarning::Kind::kConstantIntensity) continue;
      if (said_kinds_.insert(static_cast<int>(w.kind)).second)
        printWarning(path + ": " + w.text + " (said once per run)");
    }
  }
  /// After reading a cloud: a PCD VIEWPOINT other than the identity is not applied (once per
  /// run).
  void loaded(const std::string& path, const CloudLoadStats& load) {
    if (load.viewpoint.empty() || !said_notes_.insert("viewpoint").second) return;
    printWarning(path + ": its VIEWPOINT " + load.viewpoint +
                 " is not applied: the points are detected as stored, in the sensor frame (x "
                 "forward, y left, z up); transform the cloud first if they are not "
                 "(pcl::transformPointCloud; docs/input_conventions.md) (said once per run)");
  }
  /// After a detect(): the intensity scale it chose, once per scale and basis.
  void intensity(const std::string& path, const Vote3DeepDetector<pcl::PointXYZI>& detector) {
    if (detector.getModels().empty()) return;
    const std::string note = intensityScaleNote(
        detector.getLastIntensityScale(), detector.getModels().front().metadata.intensity_scale);
    if (!note.empty() && said_notes_.insert(note).second) printWarning(path + ": " + note);
  }

 private:
  std::set<int> said_kinds_;
  std::set<std::string> said_notes_;
};

}  // namespace app
}  // namespace pcl_vote3deep
