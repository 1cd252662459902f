#pragma once
// A regressor that also says how sure it is: the predictive mean and variance of a row.
#include <span>

#include "regression/regressor.hpp"

namespace tres::regression {

struct Posterior {
  double mean = 0;
  double variance = 0;  // of the learned function at the row (observation noise excluded)
};

class UncertainRegressor : public Regressor {
 public:
  // Same preconditions and thread safety as predict(); predict(row) == posterior(row).mean.
  virtual Posterior posterior(std::span<const double> row) const = 0;
};

}  // namespace tres::regression
