// tres predefined learn: the predefined controllers of section 4.5 (src/app/predefined.hpp).
#include <memory>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "app/adapt.hpp"
#include "app/commands.hpp"
#include "app/predefined.hpp"
#include "app/run_directory.hpp"
#include "core/error.hpp"

namespace tres::app {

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
  learn->add_option("--count", a->options.count, "Controllers to learn (one run each) [10]");
  learn->add_option("--seed", a->options.seed, "Seed: run i uses derive_seed(seed, i) [1]");
  learn->add_option(
      "--preset", a->options.preset,
      fmt::format("T-Resilience preset of each learning run: {} [paper]", kPresetNames));
  auto* population = learn->add_option("--population", a->population, "Override the preset");
  auto* generations = learn->add_option("--generations", a->generations, "Override the preset");
  auto* transfer_every =
      learn->add_option("--transfer-every", a->transfer_every, "Override the preset");
  learn->add_option("--threads", a->threads, "Worker threads (0: all cores; same result)");
  learn->callback([=] {
    if (population->count()) a->options.population = a->population;
    if (generations->count()) a->options.generations = a->generations;
    if (transfer_every->count()) a->options.transfer_every = a->transfer_every;
    if (a->threads < 0) throw core::InputError("--threads must be 0 or a positive number");
    std::unique_ptr<tbb::global_control> limit;
    if (a->threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(a->threads));
    const nlohmann::ordered_json file = learn_predefined(a->options, stdout);
    write_atomically(a->out, file.dump(2) + "\n");
    fmt::print("wrote {} controllers to {}\n", file["controllers"].size(), a->out);
  });
}

}  // namespace tres::app
