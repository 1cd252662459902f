#pragma once
// What the compared algorithms share in `tres adapt`: every trial on a line, and the common
// outcome from baselines::Result.
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>

#include "baselines/trials.hpp"
#include "harness/adapt_algorithms.hpp"

namespace tres::harness {

class TrialPrinter final : public baselines::Observer {
 public:
  TrialPrinter(const RunContext& run, std::size_t planned, std::size_t per_iteration = 0)
      : journal_(run.robot),
        out_(run.out),
        levels_(run.platform.levels()),
        planned_(planned),
        per_iteration_(per_iteration) {}

  void on_trial(const baselines::Trial& t) override;

 private:
  const adaptation::JournaledRobot& journal_;
  std::FILE* out_;
  int levels_;
  std::size_t planned_, per_iteration_;
  std::optional<double> best_;
};

AlgorithmOutcome common_outcome(const baselines::Result& result);

}  // namespace tres::harness
