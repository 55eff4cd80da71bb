// BackgroundFreeSpace: where a real scan leaves room for an inserted object.  A candidate box is
// free when no real return above the local ground lies inside it (grown by a margin; a KdTreeFLANN
// radius query on the scan's footprint, then an exact oriented-box test), the scan saw ground
// under it (ground returns prove the space was observed empty, not hidden), the ground there is
// flat, and its footprint overlaps none of the reserved boxes (labelled real objects, objects
// already inserted).
#pragma once

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <vector>

#include "pcl_vote3deep/simulation/background_ground_plane.h"
#include "pcl_vote3deep/simulation/scene_object.h"

namespace pcl_vote3deep {

struct FreeSpaceParameters {
  float margin = 0.4f;              ///< free space kept around the box, horizontally and above (m)
  float ground_clearance = 0.25f;   ///< real points this close to the local ground are ground (m)
  int min_ground_support = 3;       ///< ground returns within the support radius
  float min_support_radius = 2.5f;  ///< support radius: max(this, factor * range) (m)
  float support_radius_per_metre = 0.12f;
  float max_ground_step = 0.3f;  ///< |local ground height - plane height| limit (m)
};

class BackgroundFreeSpace {
 public:
  using Ptr = std::shared_ptr<BackgroundFreeSpace>;

  /// Indexes the scan; ground must have been computed on the same cloud.
  BackgroundFreeSpace(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                      const BackgroundGroundPlane& ground,
                      const FreeSpaceParameters& params = FreeSpaceParameters());

  const FreeSpaceParameters& getParameters() const { return params_; }

  /// Real returns inside the box grown by `margin` and above the local ground clearance.
  int obstaclePointsInside(const OrientedBox& box, float margin) const;
  /// Ground returns within the support radius of the box centre.
  int groundSupport(const OrientedBox& box) const;
  /// Reserves a box (labelled real object, inserted object).
  void reserve(const OrientedBox& box) { reserved_.push_back(box); }
  const std::vector<OrientedBox>& reserved() const { return reserved_; }
  /// The whole test: no obstacle inside, ground support, flat ground, no reserved overlap.
  bool isFree(const OrientedBox& box) const;

  /// True if the footprints of two boxes, each grown by margin, overlap (separating axes).
  static bool footprintsOverlap(const OrientedBox& a, const OrientedBox& b, float margin);

 private:
  const pcl::PointCloud<pcl::PointXYZI>& cloud_;
  const BackgroundGroundPlane& ground_;
  FreeSpaceParameters params_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr flat_;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
  std::vector<OrientedBox> reserved_;
};

}  // namespace pcl_vote3deep
