#include "regression/linear_nu_svr.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <libsvm/svm.h>

#include "core/error.hpp"

namespace tres::regression {

namespace {

void ignore_libsvm_output(const char*) {}

// libsvm prints its progress to stdout unless told otherwise (one process-wide setting).
void silence_libsvm() {
  [[maybe_unused]] static const bool silenced =
      (svm_set_print_string_function(&ignore_libsvm_output), true);
}

// libsvm's sparse format: (1-based index, value) for each non-zero, then index -1.
void append_nodes(std::span<const double> row, std::vector<svm_node>& nodes) {
  for (std::size_t k = 0; k < row.size(); ++k)
    if (row[k] != 0) nodes.push_back({static_cast<int>(k + 1), row[k]});
  nodes.push_back({-1, 0});
}

void check_training_data(const std::vector<Row>& rows, std::span<const double> targets) {
  if (rows.empty()) throw core::InputError("regression: cannot fit on zero rows");
  if (rows.size() != targets.size())
    throw core::InputError("regression: " + std::to_string(rows.size()) + " rows but " +
                           std::to_string(targets.size()) + " targets");
  if (rows[0].empty()) throw core::InputError("regression: rows have no features");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != rows[0].size())
      throw core::InputError("regression: row " + std::to_string(i) + " has " +
                             std::to_string(rows[i].size()) + " features, row 0 has " +
                             std::to_string(rows[0].size()));
    for (double v : rows[i])
      if (!std::isfinite(v))
        throw core::InputError("regression: row " + std::to_string(i) + " has a non-finite value");
    if (!std::isfinite(targets[i]))
      throw core::InputError("regression: target " + std::to_string(i) + " is not finite");
  }
}

svm_parameter libsvm_parameter(const NuSvrParams& params, std::size_t features) {
  svm_parameter parameter{};
  parameter.svm_type = NU_SVR;
  parameter.kernel_type = LINEAR;
  parameter.degree = 3;                                   // unused by a linear kernel
  parameter.gamma = 1.0 / static_cast<double>(features);  // unused by a linear kernel
  parameter.cache_size = params.cache_mb;
  parameter.eps = params.tolerance;
  parameter.C = params.c;
  parameter.nu = params.nu;
  parameter.shrinking = params.shrinking ? 1 : 0;
  return parameter;
}

// w = sum_i coef_i * sv_i: the linear kernel's decision function as one dot product.
std::vector<double> fold_weights(const svm_model& model, std::size_t features) {
  std::vector<double> weights(features, 0.0);
  for (int i = 0; i < model.l; ++i)
    for (const svm_node* node = model.SV[i]; node->index != -1; ++node)
      weights[node->index - 1] += model.sv_coef[0][i] * node->value;
  return weights;
}

}  // namespace

struct LinearNuSvr::LibsvmFit {
  struct ModelDeleter {
    void operator()(svm_model* model) const { svm_free_and_destroy_model(&model); }
  };
  // Declared before the model, so destroyed after it: the model's support vectors point here.
  std::vector<svm_node> nodes;
  std::unique_ptr<svm_model, ModelDeleter> model;
};

LinearNuSvr::LinearNuSvr(NuSvrParams params) : params_(params) {}

void LinearNuSvr::fit(const std::vector<Row>& rows, std::span<const double> targets) {
  check_training_data(rows, targets);
  silence_libsvm();
  auto fit = std::make_shared<LibsvmFit>();
  std::vector<std::size_t> offsets;  // where each row starts in fit->nodes
  for (const Row& row : rows) {
    offsets.push_back(fit->nodes.size());
    append_nodes(row, fit->nodes);
  }
  std::vector<svm_node*> row_starts;
  for (std::size_t offset : offsets) row_starts.push_back(fit->nodes.data() + offset);
  std::vector<double> y(targets.begin(), targets.end());
  const svm_problem problem{static_cast<int>(rows.size()), y.data(), row_starts.data()};
  const svm_parameter parameter = libsvm_parameter(params_, rows[0].size());
  if (const char* error = svm_check_parameter(&problem, &parameter))
    throw core::InputError(std::string("nu-SVR parameters: ") + error);
  fit->model.reset(svm_train(&problem, &parameter));

  weights_ = fold_weights(*fit->model, rows[0].size());
  bias_ = -fit->model->rho[0];
  libsvm_ = std::move(fit);
}

void LinearNuSvr::check_row(std::span<const double> row) const {
  if (!fitted()) throw std::logic_error("regression: predict() called before fit(); see fitted()");
  if (row.size() != weights_.size())
    throw core::InputError("regression: row has " + std::to_string(row.size()) +
                           " features, the model was fitted on " + std::to_string(weights_.size()));
}

double LinearNuSvr::predict(std::span<const double> row) const {
  check_row(row);
  double sum = bias_;
  for (std::size_t k = 0; k < row.size(); ++k) sum += weights_[k] * row[k];
  return sum;
}

double LinearNuSvr::predict_with_libsvm(std::span<const double> row) const {
  check_row(row);
  std::vector<svm_node> nodes;
  append_nodes(row, nodes);
  return svm_predict(libsvm_->model.get(), nodes.data());
}

std::size_t LinearNuSvr::support_vector_count() const {
  return fitted() ? static_cast<std::size_t>(libsvm_->model->l) : 0;
}

}  // namespace tres::regression
