// KittiLabeler: turns the labelled objects of a simulated scene into KITTI label_2 lines the
// way KITTI's annotators did: only objects inside the left colour camera's view (P2), the 2D
// box as the projected 3D box clipped to 1242x375, truncation as the share of the unclipped
// projected box outside the image, occlusion 0-2 from ray-cast visibility, alpha and
// rotation_y in KITTI's conventions, the box sizes as KITTI's annotators drew them
// (label_annotation.h), and tiny / nearly pointless objects as DontCare.
#pragma once

#include <optional>
#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/simulation/lidar_simulator.h"
#include "pcl_vote3deep/simulation/ray_caster.h"
#include "pcl_vote3deep/simulation/scene.h"
#include "pcl_vote3deep/simulation/sim_random.h"

namespace pcl_vote3deep {

struct LabelingParameters {
  /// Surface samples per object for the visibility test (area-weighted on the mesh).
  int visibility_samples = 256;
  /// Occlusion level from the visible fraction v (share of the object's surface samples whose
  /// line of sight from the sensor is not blocked by another object):
  /// v >= occlusion0_min_visible -> 0 (fully visible), v >= occlusion1_min_visible -> 1
  /// (partly occluded), else 2 (largely occluded).  KITTI's 3 ("unknown") is never produced.
  float occlusion0_min_visible = 0.8f;
  float occlusion1_min_visible = 0.4f;
  /// Objects with a 2D box shorter than this (px) or fewer LiDAR returns than min_points are
  /// written as DontCare regions (KITTI: objects too far away / too small to annotate).  KITTI's
  /// annotators label far cars whose 2D boxes are well under the benchmark's 25 px (a third of
  /// the real cars in data/, down to 14 px, out to 75 m, some with 2 returns); the benchmark
  /// ignores them at every difficulty, but a trainer sees them as cars, so they are labelled.
  float min_bbox_height = 10.0f;
  int min_points = 1;
  /// Objects with no return and no visible surface sample are not labelled at all.
  /// Objects farther than this (m, camera depth) are written as DontCare regions (KITTI: ~80 m).
  float max_label_depth = 80.0f;
};

class KittiLabeler {
 public:
  explicit KittiLabeler(const KittiCalibration& calib,
                        const LabelingParameters& params = LabelingParameters());

  const KittiCalibration& calibration() const { return calib_; }
  const LabelingParameters& parameters() const { return params_; }

  /// The geometric part of a label from a velodyne-frame box: location (bottom centre, rect
  /// camera frame), dimensions, rotation_y, alpha, 2D box and truncation.  nullopt if the box
  /// is not inside the left colour camera's view (behind it or projecting outside the image).
  std::optional<KittiObject> boxToLabel(const OrientedBox& box, const std::string& type) const;

  /// Share (0..1) of the object's surface samples visible from `origin` (their line of sight
  /// not blocked by another object).  Deterministic given seed.
  float visibleFraction(const Scene& scene, int object_index, const RayCaster& caster,
                        std::uint64_t seed,
                        const Eigen::Vector3f& origin = Eigen::Vector3f::Zero()) const;
  int occlusionLevel(float visible_fraction) const;

  /// The full label of one object given its visible fraction and LiDAR return count
  /// (nullopt: not labelled).  DontCare lines carry only the 2D box (KITTI's -1/-10/-1000).
  /// `scene` (optional) supplies the sensor tilt: the box is converted to the velodyne frame.
  /// `annotation` (optional) draws the annotators' box (annotatedLabelBox); without it the label
  /// is the mesh's tight box.
  std::optional<KittiObject> labelObject(const SceneObject& object, float visible_fraction,
                                         int num_points, const Scene* scene = nullptr,
                                         SimRandom* annotation = nullptr) const;

  /// Labels of every labelled object of a scanned scene, annotated as KITTI's annotators box
  /// (object i drawing from annotationRandom(seed, i)).
  std::vector<KittiObject> label(const Scene& scene, const RayCaster& caster,
                                 const SimulatedScan& scan, std::uint64_t seed) const;

  /// A DontCare line for a 2D region.
  static KittiObject dontCare(const Eigen::Vector4d& bbox);

 private:
  KittiCalibration calib_;
  LabelingParameters params_;
};

}  // namespace pcl_vote3deep
