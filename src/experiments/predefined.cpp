#include "experiments/predefined.hpp"

#include <chrono>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "harness/adapt.hpp"
#include "harness/algorithms/t_resilience.hpp"
#include "harness/progress.hpp"
#include "harness/version.hpp"
#include "regression/linear_nu_svr.hpp"
#include "resilience/t_resilience.hpp"

namespace tres::experiments {

using namespace harness;

nlohmann::ordered_json learn_predefined(const PredefinedLearnOptions& o, std::FILE* progress) {
  if (o.count < 1)
    throw core::InputError(fmt::format("--count must be at least 1 (got {})", o.count));
  AdaptOptions adapt;
  adapt.damage = o.learned_on;
  adapt.set("--preset", o.preset);
  if (o.population) adapt.set("--population", *o.population);
  if (o.generations) adapt.set("--generations", *o.generations);
  if (o.transfer_every) adapt.set("--transfer-every", *o.transfer_every);
  const AdaptConfig base = new_run_config(adapt);  // validates the options
  const TResilienceSettings& settings = t_resilience_settings(base);

  nlohmann::ordered_json file;
  file["format"] = 1;
  file["kind"] = "tres predefined controllers (section 4.5)";
  file["learned_on"] = base.damage.text;
  file["method"] =
      "transferability approach: T-Resilience with the accurate self-model (MuJoCo, same "
      "damage) and trials on the simulated robot (ODE) with that damage; each run's best "
      "measured controller";
  file["preset"] = settings.preset;
  file["params"] = {{"population", settings.params.population},
                    {"generations", settings.params.generations},
                    {"transfer_every", settings.params.transfer_every}};
  file["seed"] = o.seed;
  file["count"] = o.count;
  file["tres_version"] = harness::kVersion;
  file["controllers"] = nlohmann::ordered_json::array();

  // The accurate self-model: the same damage as the robot it is learned for.
  const platform::Platform& platform = platform_of(base);
  const std::unique_ptr<adaptation::SelfModel> self_model =
      platform.self_model(settings.self_model, base.damage);
  for (long long run = 1; run <= o.count; ++run) {
    const auto start = std::chrono::steady_clock::now();
    adapt.seed = core::derive_seed(o.seed, static_cast<std::uint64_t>(run));
    const AdaptConfig config = new_run_config(adapt);
    const platform::SimulatedRobot robot = platform.simulated_robot(robot_spec(config));
    const TResilienceSettings& run_settings = t_resilience_settings(config);
    regression::LinearNuSvr regression(
        std::get<regression::NuSvrParams>(run_settings.transferability));
    const resilience::Result result =
        resilience::run(run_settings.params, *self_model, *robot.robot, regression, config.seed);
    const std::optional<double> truth = true_displacement(config, result.best, result.best_trial);
    file["controllers"].push_back({{"run", run},
                                   {"seed", config.seed},
                                   {"controller", result.best},
                                   {"measured_displacement", optional_json(result.best_measured)},
                                   {"true_displacement", optional_json(truth)}});
    if (progress) {
      fmt::print(progress, "run {:>2}/{}  {}  estimate {}  ground truth {}  ({:.0f} s)\n", run,
                 o.count, short_form(result.best, platform.levels()), metres(result.best_measured),
                 metres(truth),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(progress);
    }
  }
  return file;
}

}  // namespace tres::experiments
