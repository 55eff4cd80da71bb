#include "pcl_vote3deep/engine/model_description.h"

#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

namespace {
std::string kernelText(const KernelSize& k) {
  return std::to_string(k.x) + "x" + std::to_string(k.y) + "x" + std::to_string(k.z);
}
}  // namespace

KernelSize ModelDescription::receptiveField() const {
  KernelSize rf{1, 1, 1};
  for (const LayerDescription& l : layers) {
    rf.x += l.kernel.x - 1;
    rf.y += l.kernel.y - 1;
    rf.z += l.kernel.z - 1;
  }
  return rf;
}

void ModelDescription::validate() const {
  const std::string who = "ModelDescription '" + name + "': ";
  if (input_channels <= 0)
    throw std::invalid_argument(who + "input_channels must be positive, got " +
                                std::to_string(input_channels));
  if (layers.empty()) throw std::invalid_argument(who + "no layers");
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const LayerDescription& l = layers[i];
    const std::string at = who + "layer " + std::to_string(i) + ": ";
    for (int k : {l.kernel.x, l.kernel.y, l.kernel.z})
      if (k <= 0 || k % 2 == 0 || k > 255)
        throw std::invalid_argument(at + "kernel " + kernelText(l.kernel) +
                                    " must have odd sizes in [1, 255]");
    if (l.out_channels <= 0)
      throw std::invalid_argument(at + "out_channels must be positive, got " +
                                  std::to_string(l.out_channels));
  }
  if (layers.back().relu)
    throw std::invalid_argument(who + "the last (score) layer must be linear (no ReLU)");
  if (layers.back().out_channels != 1)
    throw std::invalid_argument(who + "the last (score) layer must have 1 output channel, got " +
                                std::to_string(layers.back().out_channels));
}

}  // namespace pcl_vote3deep
