#pragma once
// nu-support vector regression with a linear kernel, trained by libsvm (svm_type NU_SVR) with
// libsvm's default parameters. A linear model folds into one weight vector and a bias,
//   f(x) = w . x + b,   w = sum_i coef_i * sv_i,   b = -rho,
// so predict() is a dot product instead of a pass over every support vector.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "regression/regressor.hpp"

namespace tres::regression {

struct NuSvrParams {
  double nu = 0.5;          // bounds the fraction of support vectors (libsvm -n)
  double c = 1.0;           // cost of errors (libsvm -c)
  double tolerance = 1e-3;  // stopping criterion (libsvm -e)
  double cache_mb = 8;      // kernel cache; libsvm's 100 MB is far more than a few rows need
  bool shrinking = true;    // libsvm -h 1
};

class LinearNuSvr final : public Regressor {
 public:
  explicit LinearNuSvr(NuSvrParams params = {});

  void fit(const std::vector<Row>& rows, std::span<const double> targets) override;
  bool fitted() const override { return libsvm_ != nullptr; }
  double predict(std::span<const double> row) const override;  // w . row + b

  // libsvm's own svm_predict on the retained libsvm model: same answer as predict(), slower;
  // there to check the folding and to measure it. Same preconditions as predict().
  double predict_with_libsvm(std::span<const double> row) const;

  const std::vector<double>& weights() const { return weights_; }
  double bias() const { return bias_; }
  std::size_t support_vector_count() const;

 private:
  void check_row(std::span<const double> row) const;

  struct LibsvmFit;  // the trained svm_model and the training nodes it points into
  NuSvrParams params_;
  std::vector<double> weights_;
  double bias_ = 0;
  std::shared_ptr<const LibsvmFit> libsvm_;  // immutable once built: copies may share it
};

}  // namespace tres::regression
