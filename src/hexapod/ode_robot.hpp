#pragma once
// The simulated "real" robot in the Open Dynamics Engine: a second engine on purpose, so the
// self-model (MuJoCo) is never exactly right, as on hardware. Damage is applied here.
#include "hexapod/body_plan.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/one_leg_action.hpp"
#include "hexapod/rollout.hpp"
#include "hexapod/trial_runner.hpp"

namespace tres::hexapod {

struct OdeSettings {
  // dWorldStep step [s], dividing 30 ms: 2 ms agrees with a 0.5 ms step as well as 1 ms does
  // (docs/self-model.md), for two thirds of the cost.
  double timestep = 0.002;
  double contact_slip = 0.001;  // force-dependent slip (dContactSlip1/2) [m/s/N]
  double contact_erp = 0.2;     // contact softness (dContactSoftERP)
  double contact_cfm = 1e-4;    // contact softness (dContactSoftCFM)
  double world_erp = 0.2;       // joint error reduction
  double world_cfm = 1e-6;      // joint constraint mixing
};

class OdeHexapod {
 public:
  OdeHexapod(const RobotDescription& robot, const Damage& damage, OdeSettings settings = {});

  // One 3 s trial from rest. Thread-safe: each call builds and destroys its own ODE world.
  RolloutOutcome simulate(const Controller& controller, const TrialSchedule& schedule = {}) const;

  // One one-leg action from rest (settled first); empty when the simulation failed.
  // Thread-safe, deterministic.
  std::optional<AccelerometerTrace> perform(const OneLegAction& action,
                                            const ActionSchedule& schedule = {}) const;

  const BodyPlan& plan() const { return plan_; }
  const OdeSettings& settings() const { return settings_; }

 private:
  BodyPlan plan_;
  OdeSettings settings_;
};

}  // namespace tres::hexapod
