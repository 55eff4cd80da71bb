// LogisticRegression: Newton / IRLS on standardised columns (see the header).
#include "pcl_vote3deep/realism/logistic_regression.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace pcl_vote3deep {

namespace {
double sigmoid(double z) {
  if (z >= 0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}
}  // namespace

void LogisticRegression::setL2(double lambda) {
  if (!(lambda >= 0) || !std::isfinite(lambda))
    throw std::invalid_argument("LogisticRegression::setL2: penalty must be finite and >= 0");
  l2_ = lambda;
}

void LogisticRegression::setMaxIterations(int n) {
  if (n < 1) throw std::invalid_argument("LogisticRegression::setMaxIterations: must be >= 1");
  max_iterations_ = n;
}

void LogisticRegression::fit(const Eigen::MatrixXd& X, const std::vector<int>& y) {
  fitted_ = false;
  const Eigen::Index n = X.rows(), d = X.cols();
  if (n == 0 || d == 0) throw std::invalid_argument("LogisticRegression::fit: empty input");
  if (static_cast<std::size_t>(n) != y.size())
    throw std::invalid_argument("LogisticRegression::fit: one label per row expected");
  for (int v : y)
    if (v != 0 && v != 1)
      throw std::invalid_argument("LogisticRegression::fit: labels must be 0/1");
  if (!X.allFinite()) throw std::invalid_argument("LogisticRegression::fit: non-finite input");

  mean_ = X.colwise().mean().transpose();
  scale_.resize(d);
  for (Eigen::Index j = 0; j < d; ++j) {
    const double var = (X.col(j).array() - mean_[j]).square().mean();
    scale_[j] = var > 1e-24 ? std::sqrt(var) : 0.0;  // 0: constant column, weight stays 0
  }
  Eigen::MatrixXd Z(n, d + 1);
  Z.col(0).setOnes();
  for (Eigen::Index j = 0; j < d; ++j) {
    if (scale_[j] > 0)
      Z.col(j + 1) = ((X.col(j).array() - mean_[j]) / scale_[j]).matrix();
    else
      Z.col(j + 1).setZero();
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(d + 1);
  Eigen::VectorXd yv(n);
  for (Eigen::Index i = 0; i < n; ++i) yv[i] = y[static_cast<std::size_t>(i)];
  // Penalty on the weights only; a tiny ridge on the intercept and on constant columns keeps
  // the Hessian invertible.
  Eigen::VectorXd pen = Eigen::VectorXd::Constant(d + 1, l2_ * static_cast<double>(n));
  pen[0] = 1e-9;
  for (Eigen::Index j = 0; j < d; ++j)
    if (scale_[j] == 0) pen[j + 1] = 1.0;
  for (int it = 0; it < max_iterations_; ++it) {
    const Eigen::VectorXd eta = Z * beta;
    Eigen::VectorXd p(n), w(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      p[i] = sigmoid(eta[i]);
      w[i] = std::max(p[i] * (1.0 - p[i]), 1e-12);
    }
    const Eigen::VectorXd grad = Z.transpose() * (p - yv) + pen.cwiseProduct(beta);
    Eigen::MatrixXd H = Z.transpose() * w.asDiagonal() * Z;
    H.diagonal() += pen;
    const Eigen::VectorXd step = H.ldlt().solve(grad);
    beta -= step;
    if (!beta.allFinite()) throw std::runtime_error("LogisticRegression::fit: diverged");
    if (step.lpNorm<Eigen::Infinity>() < 1e-10) break;
  }
  b_ = beta[0];
  w_ = beta.tail(d);
  fitted_ = true;
}

Eigen::VectorXd LogisticRegression::predict(const Eigen::MatrixXd& X) const {
  if (!fitted_) throw std::logic_error("LogisticRegression::predict: fit() first");
  if (X.cols() != w_.size())
    throw std::invalid_argument("LogisticRegression::predict: wrong number of columns");
  const Eigen::VectorXd wo = weights();
  const Eigen::VectorXd eta = (X * wo).array() + intercept();
  return eta.unaryExpr([](double z) { return sigmoid(z); });
}

Eigen::VectorXd LogisticRegression::weights() const {
  Eigen::VectorXd w(w_.size());
  for (Eigen::Index j = 0; j < w_.size(); ++j) w[j] = scale_[j] > 0 ? w_[j] / scale_[j] : 0.0;
  return w;
}

double LogisticRegression::intercept() const {
  double b = b_;
  for (Eigen::Index j = 0; j < w_.size(); ++j)
    if (scale_[j] > 0) b -= w_[j] * mean_[j] / scale_[j];
  return b;
}

}  // namespace pcl_vote3deep
