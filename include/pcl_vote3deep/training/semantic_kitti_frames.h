// SemanticKITTI scans as labelled KITTI training frames.  A SemanticKITTI scan labels every
// point, so unlike a KITTI frame, whose labels cover its camera's view only, the whole 360° scan
// is ground truth: each scan is cut into camera-like views covering it (scan_views.h,
// fullScanViews) and every view is written as an ordinary KITTI frame -- the scan's cloud, the
// view's calibration, and as labels the scan's objects in that view (semantic_kitti_objects.h:
// boxes fitted to the instances) plus a DontCare region over each instance of a class without a
// KITTI type (bicycle, motorcycle, truck, ...).  The trainer then takes positives from these
// frames (real cars at every range, with their real occlusion and sparse returns) and, by its
// hard negative mining, negatives from everything else the scans hold (real poles, trunks,
// signs, walls), with its rules unchanged: negatives stay out of the DontCare regions.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <map>
#include <string>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/kitti/semantic_kitti_labels.h"
#include "pcl_vote3deep/simulation/semantic_kitti_objects.h"

namespace pcl_vote3deep {

/// What writeSemanticKittiFrames() wrote.
struct SemanticKittiFrameCounts {
  int scans = 0;
  int frames = 0;
  int dont_care = 0;                   ///< DontCare lines over instances without a KITTI type
  std::map<std::string, int> objects;  ///< object label lines by KITTI type, over all frames
};

/// The label lines of the view `calib` of a SemanticKITTI scan: every object of
/// semanticKittiObjects(cloud, labels, calib, params) in calib's camera view, in its order, then
/// one DontCare line per instance (instance id != 0) of a class without a KITTI type whose points
/// project into the image: the image extent of those points, clipped to the image.  Throws
/// std::invalid_argument when labels and cloud differ in size.
std::vector<KittiObject> semanticKittiViewLabels(
    const pcl::PointCloud<pcl::PointXYZI>& cloud,
    const std::vector<SemanticKittiPointLabel>& labels, const KittiCalibration& calib,
    const SemanticKittiObjectParameters& params = SemanticKittiObjectParameters());

/// Writes view k of fullScanViews(reference) of every scan `ids` of the SemanticKITTI folder
/// `dir` (every labelled scan when empty) as the KITTI frame <id>_v<k> of out_dir: velodyne/
/// (the scan, unchanged), calib/ (the view's calibration) and label_2/
/// (semanticKittiViewLabels).  Throws IoError naming the folder for an id it does not hold, or
/// the file for a scan that cannot be read or a frame that cannot be written.
SemanticKittiFrameCounts writeSemanticKittiFrames(
    const std::string& dir, const std::vector<std::string>& ids, const std::string& out_dir,
    const KittiCalibration& reference,
    const SemanticKittiObjectParameters& params = SemanticKittiObjectParameters());

}  // namespace pcl_vote3deep
