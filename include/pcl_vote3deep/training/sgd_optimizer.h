// SgdOptimizer: stochastic gradient descent with momentum and L2 weight decay, the paper's
// optimiser (section V-C: momentum 0.9, learning rate 1e-3, weight decay 1e-4), followed by the
// projection of every bias onto b <= 0 after each step (section III's bias constraint).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "pcl_vote3deep/engine/network.h"

namespace pcl_vote3deep {

struct SgdOptions {
  float learning_rate = 1e-3f;
  float momentum = 0.9f;
  float weight_decay = 1e-4f;  ///< L2 weight decay on the weights (biases are not decayed)
};

/** \brief SGD with (heavy-ball) momentum on a Network's flat parameter vector.
 *
 * One step with the batch's gradient g (NetworkGradients, flatParameters() layout), for every
 * parameter w with velocity v:
 *   d = g + weight_decay * w   (weights; d = g for biases)
 *   v = momentum * v - learning_rate * d
 *   w = w + v
 * then Network::clampBiases() projects the biases onto b <= 0.  The velocity is the optimiser's
 * whole state (velocity()/setVelocity() save and restore it for checkpoints).
 */
class SgdOptimizer {
 public:
  using Ptr = std::shared_ptr<SgdOptimizer>;

  /// Throws std::invalid_argument for a non-positive or non-finite learning rate, momentum
  /// outside [0, 1) or a negative weight decay.
  explicit SgdOptimizer(const SgdOptions& options = SgdOptions());
  const SgdOptions& getOptions() const { return options_; }

  /// Applies one step to net with gradient grad.  The velocity is sized (zero) on the first
  /// step.  Throws std::invalid_argument if grad's layout is not net's, or the velocity was sized
  /// for another network.
  void step(Network& net, const NetworkGradients& grad);

  /// Steps taken so far.
  std::uint64_t steps() const { return steps_; }
  const std::vector<float>& velocity() const { return velocity_; }
  /// Restores a saved state (an empty velocity means "not started").
  void setState(const std::vector<float>& velocity, std::uint64_t steps);

 private:
  SgdOptions options_;
  std::vector<float> velocity_;
  std::uint64_t steps_ = 0;
};

}  // namespace pcl_vote3deep
