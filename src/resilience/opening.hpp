#pragma once
// An opening (a variant of T-Resilience, not the paper's): another search chooses the first
// trials, and T-Resilience's own choices take over once it is over. Everything else goes on as
// in any run: evolution in the self-model between trials, and every trial learned, as a
// discrepancy and as evidence for the self-model update. The intended one is IT&E's M-BOA on a
// behaviour map made before the damage (harness/algorithms/t_resilience.cpp): where the map
// holds gaits that still walk, its first trials find one, and T-Resilience looks on from there;
// where it does not, its trials are lost or poor and teach the search which behaviours fail.
#include <optional>

#include "adaptation/robot.hpp"

namespace tres::resilience {

class Opening {
 public:
  virtual ~Opening() = default;
  // The controller of the next trial, on T-Resilience's grid of levels; empty: the opening is
  // over, for good.
  virtual std::optional<adaptation::Parameters> next() = 0;
  // The robot's answer to the controller next() returned last.
  virtual void learn(const adaptation::Measurement& measurement) = 0;
};

}  // namespace tres::resilience
