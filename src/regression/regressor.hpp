#pragma once
// Regression: learn a function from feature rows to a number, then predict new rows.
#include <span>
#include <vector>

namespace tres::regression {

using Row = std::vector<double>;

class Regressor {
 public:
  virtual ~Regressor() = default;

  // Learns targets[i] from rows[i], replacing any earlier fit. Throws core::InputError when
  // there are no rows, rows differ in size, sizes of rows and targets differ, or a value is not
  // finite; the earlier fit, if any, is then kept.
  virtual void fit(const std::vector<Row>& rows, std::span<const double> targets) = 0;

  // False until a fit succeeds: there is nothing to predict from before that, and a caller
  // (e.g. a surrogate-assisted optimizer before its first real trial) decides what to use.
  virtual bool fitted() const = 0;

  // Safe to call from many threads at once (but not while fit() runs on the same object).
  // Throws std::logic_error before the first fit and core::InputError when the row does not
  // have the size of the training rows.
  virtual double predict(std::span<const double> row) const = 0;
};

}  // namespace tres::regression
