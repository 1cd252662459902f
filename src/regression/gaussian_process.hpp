#pragma once
// Gaussian-process regression (Rasmussen & Williams 2006, Algorithm 2.1) with a Matern 5/2
// kernel,
//   k(x, x') = s2 (1 + sqrt(5) r / l + 5 r^2 / (3 l^2)) exp(-sqrt(5) r / l),  r = |x - x'|,
// observation noise n2 on the diagonal, and a prior mean m(x) (zero unless given). The
// posterior at x is
//   mean = m(x) + k*^T K^-1 (y - m(X)),   variance = k(x, x) - k*^T K^-1 k*.
// Hyperparameters not fixed by GpParams are set at every fit by a stated rule (below), so a
// fit is a deterministic function of its data.
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "regression/uncertain_regressor.hpp"

namespace tres::regression {

using PriorMean = std::function<double(std::span<const double> row)>;

struct GpParams {
  // Length scale l: fixed, or (empty) chosen at each fit by the largest marginal likelihood
  // among `length_scale_factors` times the median distance between distinct training rows
  // (with one distinct row: half the diagonal of the unit cube of the rows' dimension).
  std::optional<double> length_scale;
  std::vector<double> length_scale_factors = {0.25, 0.5, 1, 2, 4};
  // Signal variance s2: fixed, or (empty) the targets' mean squared deviation from the prior
  // mean, at least `min_signal_variance` (a GP on a few equal targets still has some doubt).
  std::optional<double> signal_variance;
  double min_signal_variance = 1e-4;
  double noise_variance = 1e-4;  // n2, in the targets' squared unit
  PriorMean prior_mean;          // empty: zero
};

// core::InputError naming the bad parameter.
void validate(const GpParams& params);

class GaussianProcess final : public UncertainRegressor {
 public:
  explicit GaussianProcess(GpParams params = {});  // validates

  void fit(const std::vector<Row>& rows, std::span<const double> targets) override;
  bool fitted() const override { return !rows_.empty(); }
  double predict(std::span<const double> row) const override;
  Posterior posterior(std::span<const double> row) const override;

  // The hyperparameters of the current fit (std::logic_error before the first).
  double length_scale() const;
  double signal_variance() const;
  double log_marginal_likelihood() const;

 private:
  struct Fit;
  Fit solve(const std::vector<Row>& rows, const Eigen::VectorXd& residuals, double length,
            double signal) const;
  double kernel(std::span<const double> a, std::span<const double> b) const;
  double prior(std::span<const double> row) const;
  void check_row(std::span<const double> row) const;

  GpParams params_;
  std::vector<Row> rows_;
  Eigen::LLT<Eigen::MatrixXd> cholesky_;  // of K + n2 I
  Eigen::VectorXd alpha_;                 // (K + n2 I)^-1 (y - m(X))
  double length_ = 0, signal_ = 0, log_likelihood_ = 0;
};

}  // namespace tres::regression
