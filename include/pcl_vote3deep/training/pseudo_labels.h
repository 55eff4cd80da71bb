// Pseudo-labels for self-training: a model's detections on a scan nobody labelled become the
// labels of the next round.  Confident detections (score >= positive_threshold) are written as
// labels of the class; uncertain ones (score in [ignore_threshold, positive_threshold)) as
// DontCare regions over their image boxes, so that no negative is taken on them (an uncertain
// detection may be a real object: dont_care_regions.h); the rest of the scan is background,
// where the trainer takes random and mined negatives as in a labelled frame.  The scan is cut
// into camera-like views (scan_views.h), each written as an ordinary KITTI frame: velodyne/
// links to the scan (never a copy), calib/ holds the view's calibration, label_2/ the labels.
//
// A frame that has labels and a calibration (a labelled KITTI frame) is pseudo-labelled only
// outside its camera's view, which KITTI never labels: the views do not overlap the camera's,
// detections centred inside the camera's view are dropped, and the frame's own labels are
// written into every view their boxes project into.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

struct PseudoLabelOptions {
  float positive_threshold = 0.5f;  ///< detections scoring at least this become labels
  float ignore_threshold = -0.3f;   ///< ... at least this (and below the other): DontCare
  int threads = 0;                  ///< detector threads (0: OpenMP default)
};

/// One scan of an unlabelled folder.
struct UnlabelledScan {
  std::string id;          ///< frame id (the cloud's file stem)
  std::string cloud_path;  ///< the cloud file
  /// A labelled frame's calibration and labels: only the scan outside its camera's view is
  /// pseudo-labelled.  nullopt: the whole scan.
  std::optional<KittiCalibration> calibration;
  std::vector<KittiObject> labels;
};

/// The scans of a folder: a plain folder of .bin/.pcd/.ply clouds, or a KITTI-layout folder,
/// whose frames with both a label file and a calibration file are labelled frames (the rest
/// whole scans).  Throws TrainingDataError naming the folder or file: a missing folder, one with
/// no clouds, an unreadable entry (a link loop, a dangling link), a malformed label or
/// calibration file.  Clouds are not read here.
std::vector<UnlabelledScan> listUnlabelledScans(const std::string& dir);

/// What pseudo-labelling one or more scans gave.
struct PseudoLabelCounts {
  std::size_t scans = 0;
  std::size_t labelled_frames = 0;   ///< of the scans, labelled frames (outside their view only)
  std::size_t views = 0;             ///< frames written
  std::size_t positives = 0;         ///< detections that became labels (each counted once)
  std::size_t ignored = 0;           ///< detections that became DontCare regions
  std::size_t in_labelled_view = 0;  ///< detections dropped: inside a labelled camera view
  PseudoLabelCounts& operator+=(const PseudoLabelCounts& o);
};

/// Runs model (Vote3DeepDetector at the model's own settings -- orientations, refinement --
/// with the ignore threshold) over the scan and writes its views into out_dir/{velodyne,calib,
/// label_2}/ as frames `<id_prefix><scan id>_v<k>`.  Views of a whole scan are those of
/// `reference` (fullScanViews: the camera of the labelled training frames); a labelled frame's
/// are outsideViews of its own calibration.  A detection is written into every view its box
/// projects into.  Throws TrainingDataError naming the cloud for an unreadable or empty cloud
/// (or one the detector refuses), IoError if out_dir cannot be written.
PseudoLabelCounts writePseudoLabelledViews(const Model& model, const UnlabelledScan& scan,
                                           const KittiCalibration& reference,
                                           const std::string& id_prefix, const std::string& out_dir,
                                           const PseudoLabelOptions& options);

}  // namespace pcl_vote3deep
