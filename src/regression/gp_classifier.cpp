#include "regression/gp_classifier.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "regression/matern.hpp"

namespace tres::regression {

namespace {

constexpr int kMaxNewtonSteps = 100;
constexpr double kConverged = 1e-10;  // change of the Laplace objective between Newton steps

void refuse(const std::string& what) {
  throw core::InputError("Gaussian-process classifier: " + what);
}

double logistic(double z) {
  return z >= 0 ? 1 / (1 + std::exp(-z)) : std::exp(z) / (1 + std::exp(z));
}

// log sigma(z), without overflow for large |z|.
double log_logistic(double z) {
  return z >= 0 ? -std::log1p(std::exp(-z)) : z - std::log1p(std::exp(z));
}

}  // namespace

void validate(const GpClassifierParams& p) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(p.signal_variance))
    refuse(fmt::format("the signal variance is {}; it must be positive", p.signal_variance));
  if (p.length_scale && !positive(*p.length_scale))
    refuse(fmt::format("the length scale is {}; it must be positive", *p.length_scale));
  if (!p.length_scale && p.length_scale_factors.empty())
    refuse("no length scale and no length-scale factors to choose one from");
  for (double f : p.length_scale_factors)
    if (!positive(f)) refuse(fmt::format("a length-scale factor is {}; it must be positive", f));
}

struct GpClassifier::Fit {
  Eigen::VectorXd gradient, sqrt_w;
  Eigen::LLT<Eigen::MatrixXd> cholesky;
  double log_marginal_likelihood = 0;
};

GpClassifier::GpClassifier(GpClassifierParams params) : params_(std::move(params)) {
  validate(params_);
}

// Algorithm 3.1: Newton's method for the mode of the latent posterior, then the approximate
// log marginal likelihood  -a'f/2 + sum log p(y|f) - sum log diag(L).
GpClassifier::Fit GpClassifier::solve(const std::vector<Row>& rows, const Eigen::VectorXd& t,
                                      double length) const {
  const Eigen::Index n = t.size();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j)
      k(i, j) = k(j, i) = matern52(distance(rows[i], rows[j]), length, params_.signal_variance);
  const Eigen::VectorXd y = 2 * t.array() - 1;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  Fit fit;
  double objective = -INFINITY;
  for (int step = 0; step <= kMaxNewtonSteps; ++step) {
    const Eigen::VectorXd pi = f.unaryExpr([](double v) { return logistic(v); });
    const Eigen::VectorXd w = pi.array() * (1 - pi.array());
    fit.gradient = t - pi;
    fit.sqrt_w = w.array().sqrt();
    Eigen::MatrixXd b = fit.sqrt_w.asDiagonal() * k * fit.sqrt_w.asDiagonal();
    b.diagonal().array() += 1;
    fit.cholesky.compute(b);
    if (fit.cholesky.info() != Eigen::Success)
      throw std::runtime_error("Gaussian-process classifier: I + W K W is not positive definite");
    double log_likelihood = 0;
    for (Eigen::Index i = 0; i < n; ++i) log_likelihood += log_logistic(y[i] * f[i]);
    const Eigen::MatrixXd l = fit.cholesky.matrixL();
    // a = K^-1 f at the mode, where K^-1 f = gradient.
    fit.log_marginal_likelihood =
        -0.5 * f.dot(fit.gradient) + log_likelihood - l.diagonal().array().log().sum();
    const double current = -0.5 * f.dot(fit.gradient) + log_likelihood;
    if (step == kMaxNewtonSteps || std::abs(current - objective) < kConverged) break;
    objective = current;
    const Eigen::VectorXd rhs = w.asDiagonal() * f + fit.gradient;
    const Eigen::VectorXd a =
        rhs - fit.sqrt_w.asDiagonal() * fit.cholesky.solve(fit.sqrt_w.asDiagonal() * (k * rhs));
    f = k * a;
  }
  return fit;
}

void GpClassifier::fit(const std::vector<Row>& rows, const std::vector<bool>& outcomes) {
  if (rows.empty()) refuse("no rows to fit");
  if (rows.size() != outcomes.size())
    refuse(fmt::format("{} rows but {} outcomes", rows.size(), outcomes.size()));
  check_rows(rows, "Gaussian-process classifier");
  Eigen::VectorXd t(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) t[static_cast<Eigen::Index>(i)] = outcomes[i];
  const std::vector<double> lengths =
      length_scales(params_.length_scale, params_.length_scale_factors, rows);
  std::optional<Fit> best;
  double best_length = 0;
  for (double length : lengths) {  // the first of equal likelihoods wins: deterministic
    Fit candidate = solve(rows, t, length);
    if (!best || candidate.log_marginal_likelihood > best->log_marginal_likelihood) {
      best = std::move(candidate);
      best_length = length;
    }
  }
  rows_ = rows;
  gradient_ = std::move(best->gradient);
  sqrt_w_ = std::move(best->sqrt_w);
  cholesky_ = std::move(best->cholesky);
  length_ = best_length;
}

Eigen::VectorXd GpClassifier::kernel_column(std::span<const double> row) const {
  if (!fitted()) throw std::logic_error("Gaussian-process classifier: predict before any fit");
  if (row.size() != rows_[0].size())
    refuse(
        fmt::format("a row of {} values; the training rows have {}", row.size(), rows_[0].size()));
  Eigen::VectorXd k(static_cast<Eigen::Index>(rows_.size()));
  for (std::size_t i = 0; i < rows_.size(); ++i)
    k[static_cast<Eigen::Index>(i)] =
        matern52(distance(rows_[i], row), length_, params_.signal_variance);
  return k;
}

double GpClassifier::latent_mean(std::span<const double> row) const {
  return kernel_column(row).dot(gradient_);
}

double GpClassifier::latent_variance(std::span<const double> row) const {
  const Eigen::VectorXd v = cholesky_.matrixL().solve(sqrt_w_.asDiagonal() * kernel_column(row));
  return std::max(0.0, params_.signal_variance - v.squaredNorm());
}

// Algorithm 3.2 with MacKay's probit approximation of the averaged logistic.
double GpClassifier::probability(std::span<const double> row) const {
  const Eigen::VectorXd k = kernel_column(row);
  const double mean = k.dot(gradient_);
  const Eigen::VectorXd v = cholesky_.matrixL().solve(sqrt_w_.asDiagonal() * k);
  const double variance = std::max(0.0, params_.signal_variance - v.squaredNorm());
  return logistic(mean / std::sqrt(1 + std::numbers::pi * variance / 8));
}

double GpClassifier::length_scale() const {
  if (!fitted()) throw std::logic_error("Gaussian-process classifier: no fit yet");
  return length_;
}

}  // namespace tres::regression
