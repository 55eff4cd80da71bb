#include "pcl_vote3deep/training/hinge_loss.h"

#include <stdexcept>
#include <string>

namespace pcl_vote3deep {

float hingeLoss(float score, int label, float* grad) {
  const float y = label > 0 ? 1.0f : -1.0f;
  const float m = 1.0f - y * score;
  if (grad) *grad = m > 0.0f ? -y : 0.0f;
  return m > 0.0f ? m : 0.0f;
}

double hingeLoss(const std::vector<float>& scores, const std::vector<int>& labels,
                 std::vector<float>* grads) {
  if (scores.size() != labels.size())
    throw std::invalid_argument("hingeLoss: " + std::to_string(scores.size()) + " scores but " +
                                std::to_string(labels.size()) + " labels");
  if (grads) grads->assign(scores.size(), 0.0f);
  double sum = 0.0;
  for (std::size_t i = 0; i < scores.size(); ++i)
    sum += hingeLoss(scores[i], labels[i], grads ? &(*grads)[i] : nullptr);
  return sum;
}

}  // namespace pcl_vote3deep
