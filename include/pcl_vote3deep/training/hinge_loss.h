// The linear hinge loss of the paper's eq. 4, the training loss of the class networks.
#pragma once

#include <cstddef>
#include <vector>

namespace pcl_vote3deep {

/// Linear hinge loss max(0, 1 - y * score) for label y in {-1, +1} (paper eq. 4; label > 0 is
/// +1, anything else -1).  If grad is given it receives dLoss/dscore (-y where the loss is
/// positive, else 0; at the kink, loss 0, the gradient is 0).
float hingeLoss(float score, int label, float* grad = nullptr);

/// Sum of hingeLoss over scores[i] with labels[i]; grads (if given) is resized and receives
/// each dLoss/dscore[i].  Throws std::invalid_argument if the sizes differ.
double hingeLoss(const std::vector<float>& scores, const std::vector<int>& labels,
                 std::vector<float>* grads = nullptr);

}  // namespace pcl_vote3deep
