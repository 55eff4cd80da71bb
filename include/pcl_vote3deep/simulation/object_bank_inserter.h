// ObjectBankInserter: real objects of an ObjectBank inserted into real or simulated scans.  Each
// object keeps its range and is turned about the sensor's vertical axis to a new azimuth inside
// the camera's view (and mirrored across the x-z plane at random), lifted onto the scan's local
// ground, and placed only in free space (BackgroundFreeSpace: ground seen under it, no return
// inside it, no overlap with a labelled or already inserted box).  Occlusion follows the hybrid
// frames' rules on the scan's rays, here as a range image of the sensor (cells of azimuth x
// elevation): an inserted point behind a return of the scan or of another inserted object in
// its cell is removed (the object is hidden there), a return of the scan behind an inserted
// object is removed (the object hides it), and an insertion may hide only a small share of a
// labelled real object's points.  The inserted objects are labelled with their real label's
// size and class, their 2D box, truncation and alpha from the new place (KittiLabeler) and an
// occlusion level no lower than the real one.  Objects are placed only inside the camera's view,
// where KITTI labels every object, so an unlabelled object of a real scan (outside the view)
// never meets an inserted one, and training (which works on the camera's view) never takes one
// for a negative.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/simulation/background_free_space.h"
#include "pcl_vote3deep/simulation/background_ground_plane.h"
#include "pcl_vote3deep/simulation/kitti_labeler.h"
#include "pcl_vote3deep/simulation/object_bank.h"

namespace pcl_vote3deep {

struct BankInsertionParameters {
  int min_objects = 2;  ///< objects inserted per scan, uniform in [min, max]
  int max_objects = 6;
  /// New azimuths are uniform in |azimuth| <= this (deg): the left colour camera's view.
  float max_abs_azimuth_deg = 40.0f;
  float mirror_probability = 0.5f;
  /// Range image cells (deg): about the HDL-64E's azimuth step (0.17) and ring spacing (0.33-0.5).
  float azimuth_cell_deg = 0.2f;
  float elevation_cell_deg = 0.4f;
  /// A point counts as behind another in its cell when farther by more than this (m).
  float occlusion_tolerance = 0.1f;
  /// An insertion may hide at most this share of a labelled real object's points.
  float max_hidden_label_fraction = 0.1f;
  /// Inserted objects left with fewer visible points are not placed there.
  int min_visible_points = 10;
  int attempts_per_object = 40;
  /// Bank objects are drawn class by class (a class uniformly among those in the bank, then
  /// one of its objects), so that the rare classes are inserted as often as cars.
  bool balance_classes = true;
  FreeSpaceParameters free_space;
};

/// One scan after insertion.
struct BankInsertion {
  pcl::PointCloud<pcl::PointXYZI> cloud;  ///< the scan's kept points, then the inserted ones
  std::vector<KittiObject> labels;        ///< the scan's labels, then the inserted objects'
  std::vector<BankObject> inserted;       ///< as placed, with their visible points
  std::vector<int> point_source;          ///< per point: -1 scan, else index into inserted
  std::size_t removed_scan_points = 0;    ///< returns of the scan hidden by inserted objects
  std::size_t removed_object_points = 0;  ///< inserted points hidden by the scan or each other
  bool ground_found = false;
};

class ObjectBankInserter {
 public:
  ObjectBankInserter(const ObjectBank& bank,
                     const BankInsertionParameters& params = BankInsertionParameters(),
                     const LabelingParameters& labeling = LabelingParameters());

  const BankInsertionParameters& getParameters() const { return params_; }

  /// Inserts objects already placed (placedBankObject; no free-space test): occlusion both
  /// ways, labels appended to `labels`.
  BankInsertion insert(const pcl::PointCloud<pcl::PointXYZI>& scan,
                       const std::vector<KittiObject>& labels, const KittiCalibration& calib,
                       const std::vector<BankObject>& placed) const;

  /// Random bank objects at random azimuths, in the scan's free space; reproducible from
  /// (seed, frame).  A scan without a ground plane gets no object.
  BankInsertion generate(const pcl::PointCloud<pcl::PointXYZI>& scan,
                         const std::vector<KittiObject>& labels, const KittiCalibration& calib,
                         std::uint64_t seed, int frame) const;

 private:
  const ObjectBank& bank_;
  BankInsertionParameters params_;
  LabelingParameters labeling_;
};

}  // namespace pcl_vote3deep
