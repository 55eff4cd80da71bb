#include "pcl_vote3deep/training/sgd_optimizer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

SgdOptimizer::SgdOptimizer(const SgdOptions& options) : options_(options) {
  if (!(options.learning_rate > 0.0f) || !std::isfinite(options.learning_rate))
    throw std::invalid_argument("SgdOptimizer: learning rate must be positive and finite");
  if (!(options.momentum >= 0.0f && options.momentum < 1.0f))
    throw std::invalid_argument("SgdOptimizer: momentum must be in [0, 1)");
  if (!(options.weight_decay >= 0.0f) || !std::isfinite(options.weight_decay))
    throw std::invalid_argument("SgdOptimizer: weight decay must be >= 0 and finite");
}

void SgdOptimizer::step(Network& net, const NetworkGradients& grad) {
  if (!grad.matches(net))
    throw std::invalid_argument("SgdOptimizer::step: gradient layout does not match the network");
  const std::size_t n = net.parameterCount();
  if (velocity_.empty()) velocity_.assign(n, 0.0f);
  if (velocity_.size() != n)
    throw std::invalid_argument("SgdOptimizer::step: state is for a network with " +
                                std::to_string(velocity_.size()) + " parameters, this one has " +
                                std::to_string(n));
  const float lr = options_.learning_rate, mu = options_.momentum, wd = options_.weight_decay;
  const std::vector<float>& g = grad.values();
  std::size_t k = 0;  // parameters() blocks are in flatParameters() order
  for (const ParameterBlock& b : net.parameters()) {
    const float decay = b.is_bias ? 0.0f : wd;
    for (std::size_t i = 0; i < b.size; ++i, ++k) {
      const float d = g[k] + decay * b.data[i];
      velocity_[k] = mu * velocity_[k] - lr * d;
      b.data[i] += velocity_[k];
    }
  }
  net.clampBiases();
  ++steps_;
}

void SgdOptimizer::setState(const std::vector<float>& velocity, std::uint64_t steps) {
  velocity_ = velocity;
  steps_ = steps;
}

}  // namespace pcl_vote3deep
