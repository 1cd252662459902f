#pragma once
// Gaussian-process classification with a logistic likelihood and the Laplace approximation
// (Rasmussen & Williams 2006, Algorithms 3.1 and 3.2), Matern 5/2 kernel: the probability of a
// yes/no outcome of a row, e.g. that the robot's sensors keep track of a gait, from the rows
// whose outcome was seen. The latent function has prior mean 0 (a probability of 1/2 far from
// every row) and signal variance s2; the predictive probability is MacKay's probit
// approximation of the latent posterior averaged through the logistic,
//   p = sigma(mean / sqrt(1 + pi var / 8)).
// The length scale is chosen at each fit by the largest approximate marginal likelihood among
// `length_scale_factors` times base_length_scale (matern.hpp), so a fit is a deterministic
// function of its data.
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "regression/regressor.hpp"

namespace tres::regression {

struct GpClassifierParams {
  // s2 of the latent (logit) function: a latent standard deviation of 2 lets a few consistent
  // outcomes move a probability to about 0.1 or 0.9, no further.
  double signal_variance = 4.0;
  std::optional<double> length_scale;  // fixed, or chosen (above)
  std::vector<double> length_scale_factors = {0.25, 0.5, 1, 2, 4};
};

// core::InputError naming the bad parameter.
void validate(const GpClassifierParams& params);

class GpClassifier {
 public:
  explicit GpClassifier(GpClassifierParams params = {});  // validates

  // Learns outcome[i] (true: yes) of rows[i], replacing any earlier fit; core::InputError for
  // no rows, rows of different sizes, a value not finite or sizes that differ.
  void fit(const std::vector<Row>& rows, const std::vector<bool>& outcomes);
  bool fitted() const { return !rows_.empty(); }
  // The probability of yes; std::logic_error before the first fit, core::InputError for a
  // row of another size. Thread-safe between fits.
  double probability(std::span<const double> row) const;
  // The latent posterior's mean and variance at the row (for tests and diagnostics).
  double latent_mean(std::span<const double> row) const;
  double latent_variance(std::span<const double> row) const;
  double length_scale() const;  // of the current fit

 private:
  struct Fit;
  Fit solve(const std::vector<Row>& rows, const Eigen::VectorXd& labels, double length) const;
  Eigen::VectorXd kernel_column(std::span<const double> row) const;

  GpClassifierParams params_;
  std::vector<Row> rows_;
  Eigen::VectorXd gradient_;              // t - pi at the mode (t: 1 yes, 0 no)
  Eigen::VectorXd sqrt_w_;                // sqrt(pi (1 - pi)) at the mode
  Eigen::LLT<Eigen::MatrixXd> cholesky_;  // of I + W^1/2 K W^1/2
  double length_ = 0;
};

}  // namespace tres::regression
