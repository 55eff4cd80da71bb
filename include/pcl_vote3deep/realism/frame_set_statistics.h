// FrameSetStatistics: the one interface of the realism module's statistics (RealismStatistics,
// SimToRealStatistics): parameters set and read back, the figures of one frame from its cloud,
// labels and calibration (compute), and the pooled figures of a set of frames (summarize).  The
// same code runs on real, simulated and hybrid frames, so two sets are compared figure by
// figure; code that walks a data set (vote3deep_realism) takes any of them.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace pcl_vote3deep {

template <typename ParametersT, typename FrameT, typename SummaryT>
class FrameSetStatistics {
 public:
  using Parameters = ParametersT;
  using Frame = FrameT;
  using Summary = SummaryT;

  FrameSetStatistics() = default;
  explicit FrameSetStatistics(const Parameters& p) : params_(p) {}
  virtual ~FrameSetStatistics() = default;

  void setParameters(const Parameters& p) { params_ = p; }
  const Parameters& getParameters() const { return params_; }

  /// Figures of one frame (a velodyne cloud in the sensor frame, reflectance in intensity);
  /// labels and calibration for the per-object figures (an empty label list counts none).
  virtual Frame compute(const pcl::PointCloud<pcl::PointXYZI>& cloud,
                        const std::vector<KittiObject>& labels,
                        const KittiCalibration& calib) const = 0;
  /// Pooled figures of a set of frames.
  virtual Summary summarize(const std::vector<Frame>& frames) const = 0;

 protected:
  Parameters params_;
};

}  // namespace pcl_vote3deep
