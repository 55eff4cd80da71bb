// The paper's models and class boxes: Table I's Models A-E built for a class's receptive field,
// the fixed per-class boxes (section III) and the receptive field a box needs.
#pragma once

#include <string>

#include "pcl_vote3deep/engine/model_description.h"

namespace pcl_vote3deep {

/// Fixed bounding box of a class in metres: length along x, width along y, height along z of
/// the (rotated) grid frame.
struct ObjectBox {
  float length = 0.0f, width = 0.0f, height = 0.0f;
};

/// Default fixed boxes, sizes near the 95th percentile of the training labels (kitti/):
/// Car 4.5 x 1.9 x 1.7, Pedestrian 1.0 x 0.9 x 1.9, Cyclist 1.9 x 0.9 x 1.9 (l x w x h, m).
/// Placeholders: the trainer (training/example_extractor.h, classBoxFromLabels) replaces them
/// with the 95th percentile of its own ground truth (paper section III).  Case-insensitive;
/// throws std::invalid_argument for other names.
ObjectBox defaultClassBox(const std::string& class_name);

/// Receptive field (cells per axis) for a class box: per axis the smallest odd cell count
/// >= size / cell_size + margin_cells, i.e. the box plus at least margin_cells of context (one
/// cell by default, covering the discretisation offset), rounded up to odd so the detection cell
/// is the centre.  Car at 0.2 m: 22.5+1 -> 25, 9.5+1 -> 11, 8.5+1 -> 11.
KernelSize receptiveFieldForBox(const ObjectBox& box, float cell_size = kDefaultCellSize,
                                float margin_cells = 1.0f);

/// The paper's Table I models: A: RF; B: 3^3, RF; C: 5^3, RF; D: 3^3, 3^3, RF; E: 5^3, 3^3, RF.
/// Hidden layers have hidden_filters maps and ReLU; the final layer is linear with one output
/// and kernel total_rf - sum(k_i - 1), so the network's total receptive field is total_rf.
/// Throws std::invalid_argument for an unknown model letter or a receptive field too small.
ModelDescription paperModel(char model, const KernelSize& total_rf, int hidden_filters = 8,
                            int input_channels = 6);
/// paperModel() with the receptive field from receptiveFieldForBox(box, cell_size).
ModelDescription paperModel(char model, const ObjectBox& box, float cell_size = kDefaultCellSize,
                            int hidden_filters = 8, int input_channels = 6);

}  // namespace pcl_vote3deep
