// tres predefined learn: the predefined controllers of section 4.5
// (src/experiments/predefined.hpp).
#include <memory>

#include <fmt/format.h>

#include "cli/algorithm_option.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "experiments/predefined.hpp"
#include "harness/adapt.hpp"
#include "harness/run_directory.hpp"

namespace tres::cli {

using namespace harness;
using namespace experiments;

void add_predefined_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "predefined", "Predefined controllers (section 4.5), for tres adapt --algorithm predefined");
  cmd->require_subcommand(1);
  CLI::App* learn = cmd->add_subcommand(
      "learn",
      "Learn controllers for the robot without its two middle legs (transferability approach), "
      "one per seed, and write them to a file");
  struct Arguments {
    PredefinedLearnOptions options;
    long long population = 0, generations = 0, transfer_every = 0, threads = 0;
    std::string out;
  };
  auto a = std::make_shared<Arguments>();
  learn->add_option("--out", a->out, "The file to write (JSON)")->required();
  learn->add_option("--count", a->options.count, "Controllers to learn (one run each) [10]")
      ->check(core::whole_number<long long>(1, experiments::kMaxPredefinedCount));
  learn->add_option("--seed", a->options.seed, "Seed: run i uses derive_seed(seed, i) [1]")
      ->check(core::seed_number());
  learn->add_option(
      "--preset", a->options.preset,
      fmt::format("T-Resilience preset of each learning run: {} [paper]", kPresetNames));
  auto* population = learn->add_option("--population", a->population, "Override the preset")
                         ->check(algorithm_option_range("--population"));
  auto* generations = learn->add_option("--generations", a->generations, "Override the preset")
                          ->check(algorithm_option_range("--generations"));
  auto* transfer_every =
      learn->add_option("--transfer-every", a->transfer_every, "Override the preset")
          ->check(algorithm_option_range("--transfer-every"));
  learn->add_option("--threads", a->threads, "Worker threads (0: all cores; same result)")
      ->check(core::whole_number<long long>(0, core::kMaxThreads));
  learn->callback([=] {
    if (population->count()) a->options.population = a->population;
    if (generations->count()) a->options.generations = a->generations;
    if (transfer_every->count()) a->options.transfer_every = a->transfer_every;
    const core::ThreadCap threads_cap(a->threads);
    const nlohmann::ordered_json file = learn_predefined(a->options, stdout);
    write_atomically(a->out, file.dump(2) + "\n");
    fmt::print("wrote {} controllers to {}\n", file["controllers"].size(), a->out);
  });
}

}  // namespace tres::cli
