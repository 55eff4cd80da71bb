// ModelDescription: the architecture of a Vote3Deep network -- input channels and the stack of
// sparse convolutional layers (kernel, output maps, ReLU or linear), the last being the linear
// 1-channel score layer.  The paper's Models A-E are built by paperModel() (paper_models.h).
#pragma once

#include <string>
#include <vector>

#include "pcl_vote3deep/engine/sparse_voting_convolution.h"

namespace pcl_vote3deep {

/// One layer of a model: kernel, output feature maps, ReLU or linear.
struct LayerDescription {
  KernelSize kernel;
  int out_channels = 8;
  bool relu = true;
  bool operator==(const LayerDescription& o) const {
    return kernel == o.kernel && out_channels == o.out_channels && relu == o.relu;
  }
};

/// Architecture of a network: input channels and the layer stack (last layer = score layer).
struct ModelDescription {
  std::string name;        ///< "A".."E" for the paper's models, free text otherwise
  int input_channels = 6;  ///< the paper's 6 features: occupancy, mean/var reflectance, 3 shape
  std::vector<LayerDescription> layers;

  /// Total receptive field: 1 + sum(k_i - 1) per axis.
  KernelSize receptiveField() const;
  /// Throws std::invalid_argument naming the problem: no layers, non-positive or even kernel
  /// sizes, non-positive channel counts, a ReLU on the last layer, more than one output channel.
  void validate() const;
  bool operator==(const ModelDescription& o) const {
    return name == o.name && input_channels == o.input_channels && layers == o.layers;
  }
};

}  // namespace pcl_vote3deep
