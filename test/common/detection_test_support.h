// Helpers for detector tests: a hand-built template model that scores box-shaped clusters of
// occupied cells, and synthetic objects (solid point lattices) at known poses.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <memory>

#include "pcl_vote3deep/detection/vote3deep_detector.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/engine/paper_models.h"
#include "pcl_vote3deep/features/voxel_feature_estimation.h"
#include "pcl_vote3deep/geometry/oriented_box.h"

namespace pcl_vote3deep::test {

/// A linear one-layer (Model A) network whose occupancy weights are +1 inside an axis-aligned
/// template box l x w x h around the centre tap and -1 elsewhere: its score at a cell is
/// (occupied cells inside the template) - (occupied cells outside), highest where a box-shaped
/// object lies along the grid's x axis centred on that cell.
inline Model templateModel(const std::string& cls, float l, float w, float h, int bins,
                           float threshold, float cell = 0.2f) {
  const ObjectBox box{l + 0.4f, w + 0.4f, h + 0.4f};
  Model m;
  m.network = std::make_shared<Network>(paperModel('A', box, cell));
  SparseVotingConvolution& layer = m.network->layer(0);
  const KernelSize k = layer.kernel();
  const int cin = layer.inChannels();
  std::vector<float>& wts = layer.weights();
  std::fill(wts.begin(), wts.end(), 0.0f);
  for (int dx = 0; dx < k.x; ++dx)
    for (int dy = 0; dy < k.y; ++dy)
      for (int dz = 0; dz < k.z; ++dz) {
        const float ox = (dx - k.x / 2) * cell, oy = (dy - k.y / 2) * cell,
                    oz = (dz - k.z / 2) * cell;
        const bool inside =
            std::abs(ox) <= 0.5f * l && std::abs(oy) <= 0.5f * w && std::abs(oz) <= 0.5f * h;
        wts[static_cast<std::size_t>(((dx * k.y + dy) * k.z + dz) * cin + kOccupancy)] =
            inside ? 1.0f : -1.0f;
      }
  m.metadata.class_name = cls;
  m.metadata.cell_size = cell;
  m.metadata.box = box;
  m.metadata.orientation_bins = bins;
  m.metadata.score_threshold = threshold;
  return m;
}

/// `det` with the one model `m`, one thread, on `cloud`.
inline void useTemplateModel(Vote3DeepDetector<pcl::PointXYZI>& det, const Model& m,
                             const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& cloud) {
  det.addModel(m);
  det.setNumThreads(1);
  det.setInputCloud(cloud);
}

/// A car-sized box (4 x 1.6 x 1.4 m) standing on z = -0.9 m at (x, y) with the given heading.
inline OrientedBox carAt(float x, float y, float heading) {
  return OrientedBox::fromCenter(Eigen::Vector3f(x, y, -0.9f), 4.0f, 1.6f, 1.4f, heading);
}

/// A solid lattice of points (spacing 0.1 m) filling `box`, with intensity 0.5.
inline void addSolidBox(pcl::PointCloud<pcl::PointXYZI>& cloud, const OrientedBox& box,
                        float spacing = 0.1f) {
  const float c = std::cos(box.yaw), s = std::sin(box.yaw);
  for (float u = -0.5f * box.length + 0.05f; u < 0.5f * box.length; u += spacing)
    for (float v = -0.5f * box.width + 0.05f; v < 0.5f * box.width; v += spacing)
      for (float z = 0.05f; z < box.height; z += spacing) {
        pcl::PointXYZI p;
        p.x = box.bottom_center.x() + c * u - s * v;
        p.y = box.bottom_center.y() + s * u + c * v;
        p.z = box.bottom_center.z() + z;
        p.intensity = 0.5f;
        cloud.push_back(p);
      }
}

}  // namespace pcl_vote3deep::test
