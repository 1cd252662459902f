#include "regression/gaussian_process.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "regression/matern.hpp"

namespace tres::regression {

namespace {

void refuse(const std::string& what) {
  throw core::InputError("Gaussian process: " + what);
}

}  // namespace

void validate(const GpParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (p.length_scale && !positive(*p.length_scale))
    refuse(fmt::format("the length scale is {}; it must be positive", *p.length_scale));
  if (!p.length_scale && p.length_scale_factors.empty())
    refuse("no length scale and no length-scale factors to choose one from");
  for (double f : p.length_scale_factors)
    if (!positive(f)) refuse(fmt::format("a length-scale factor is {}; it must be positive", f));
  if (p.signal_variance && !positive(*p.signal_variance))
    refuse(fmt::format("the signal variance is {}; it must be positive", *p.signal_variance));
  if (!positive(p.min_signal_variance)) refuse("the minimum signal variance must be positive");
  if (!positive(p.noise_variance))
    refuse(
        fmt::format("the noise variance is {}; it must be positive (it keeps the kernel "
                    "matrix invertible)",
                    p.noise_variance));
}

struct GaussianProcess::Fit {
  Eigen::LLT<Eigen::MatrixXd> cholesky;
  Eigen::VectorXd alpha;
  double log_likelihood = 0;
};

GaussianProcess::GaussianProcess(GpParams params) : params_(std::move(params)) {
  validate(params_);
}

double GaussianProcess::prior(std::span<const double> row) const {
  return params_.prior_mean ? params_.prior_mean(row) : 0.0;
}

double GaussianProcess::kernel(std::span<const double> a, std::span<const double> b) const {
  return matern52(distance(a, b), length_, signal_);
}

GaussianProcess::Fit GaussianProcess::solve(const std::vector<Row>& rows,
                                            const Eigen::VectorXd& residuals, double length,
                                            double signal) const {
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j)
      k(i, j) = k(j, i) = matern52(distance(rows[i], rows[j]), length, signal);
  k.diagonal().array() += params_.noise_variance;
  Fit fit;
  fit.cholesky.compute(k);
  if (fit.cholesky.info() != Eigen::Success)
    throw std::runtime_error("Gaussian process: the kernel matrix is not positive definite");
  fit.alpha = fit.cholesky.solve(residuals);
  const Eigen::MatrixXd l = fit.cholesky.matrixL();
  fit.log_likelihood = -0.5 * residuals.dot(fit.alpha) - l.diagonal().array().log().sum() -
                       0.5 * static_cast<double>(n) * std::log(2 * std::numbers::pi);
  return fit;
}

void GaussianProcess::fit(const std::vector<Row>& rows, std::span<const double> targets) {
  if (rows.empty()) refuse("no rows to fit");
  if (rows.size() != targets.size())
    refuse(fmt::format("{} rows but {} targets", rows.size(), targets.size()));
  check_rows(rows, "Gaussian process");
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (!std::isfinite(targets[i])) refuse(fmt::format("target {} is not finite", i + 1));
  Eigen::VectorXd residuals(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    residuals[static_cast<Eigen::Index>(i)] = targets[i] - prior(rows[i]);

  const double signal = params_.signal_variance.value_or(
      std::max(params_.min_signal_variance, residuals.squaredNorm() / residuals.size()));
  const std::vector<double> lengths =
      length_scales(params_.length_scale, params_.length_scale_factors, rows);
  std::optional<Fit> best;
  double best_length = 0;
  for (double length : lengths) {  // the first of equal likelihoods wins: deterministic
    Fit candidate = solve(rows, residuals, length, signal);
    if (!best || candidate.log_likelihood > best->log_likelihood) {
      best = std::move(candidate);
      best_length = length;
    }
  }
  rows_ = rows;
  cholesky_ = std::move(best->cholesky);
  alpha_ = std::move(best->alpha);
  log_likelihood_ = best->log_likelihood;
  length_ = best_length;
  signal_ = signal;
}

void GaussianProcess::check_row(std::span<const double> row) const {
  if (!fitted()) throw std::logic_error("Gaussian process: predict before any fit");
  if (row.size() != rows_[0].size())
    refuse(
        fmt::format("a row of {} values; the training rows have {}", row.size(), rows_[0].size()));
}

double GaussianProcess::predict(std::span<const double> row) const {
  return posterior(row).mean;
}

Posterior GaussianProcess::posterior(std::span<const double> row) const {
  check_row(row);
  Eigen::VectorXd k_star(static_cast<Eigen::Index>(rows_.size()));
  for (std::size_t i = 0; i < rows_.size(); ++i)
    k_star[static_cast<Eigen::Index>(i)] = kernel(rows_[i], row);
  const Eigen::VectorXd v = cholesky_.matrixL().solve(k_star);
  return {prior(row) + k_star.dot(alpha_), std::max(0.0, signal_ - v.squaredNorm())};
}

double GaussianProcess::length_scale() const {
  if (!fitted()) throw std::logic_error("Gaussian process: no fit yet");
  return length_;
}
double GaussianProcess::signal_variance() const {
  if (!fitted()) throw std::logic_error("Gaussian process: no fit yet");
  return signal_;
}
double GaussianProcess::log_marginal_likelihood() const {
  if (!fitted()) throw std::logic_error("Gaussian process: no fit yet");
  return log_likelihood_;
}

}  // namespace tres::regression
