// LogisticRegression: a small L2-regularised logistic-regression classifier (Newton / IRLS on
// standardised columns) -- the realism tooling's test of whether simulated cells can be told from
// real ones (SimToRealStatistics; its AUC is evaluation/area_under_roc_curve.h).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pcl_vote3deep {

class LogisticRegression {
 public:
  /// L2 penalty on the (standardised) weights, not on the intercept; >= 0.
  void setL2(double lambda);
  double getL2() const { return l2_; }
  /// Newton iterations (each solves one d x d system); stops earlier when the step is < 1e-10.
  void setMaxIterations(int n);
  int getMaxIterations() const { return max_iterations_; }

  /// Fits p(y = 1 | x) = 1 / (1 + exp(-(b + w . x))).  X: n x d, y: n labels in {0, 1}.
  /// Columns are standardised internally (a constant column gets weight 0).  Throws
  /// std::invalid_argument on mismatched sizes, labels other than 0/1, an empty X or
  /// non-finite values.
  void fit(const Eigen::MatrixXd& X, const std::vector<int>& y);
  /// Probabilities of class 1 for the rows of X (fit() first; same number of columns).
  Eigen::VectorXd predict(const Eigen::MatrixXd& X) const;

  /// Weights and intercept in the original (unstandardised) units of X.
  Eigen::VectorXd weights() const;
  double intercept() const;
  bool fitted() const { return fitted_; }

 private:
  double l2_ = 1e-3;
  int max_iterations_ = 50;
  bool fitted_ = false;
  Eigen::VectorXd mean_, scale_;  ///< standardisation: (x - mean) / scale
  Eigen::VectorXd w_;             ///< standardised weights
  double b_ = 0;                  ///< standardised intercept
};

}  // namespace pcl_vote3deep
