// tres experiment: the paper's validation experiments (appendix E: src/app/appendix_e.hpp).
#include <memory>

#include <tbb/global_control.h>

#include "app/appendix_e.hpp"
#include "app/commands.hpp"
#include "core/error.hpp"

namespace tres::app {

void add_experiment_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("experiment", "The paper's validation experiments");
  cmd->require_subcommand(1);
  CLI::App* e = cmd->add_subcommand(
      "appendix-e",
      "Local search and policy gradient with many evaluations on the self-model (noise-free): "
      "median performance of the current controller (the paper's) and best so far at 25, 30, 50, "
      "60, 1000, 2e4, 1e5 evaluations; stopped runs continue");
  auto o = std::make_shared<AppendixEOptions>();
  auto threads = std::make_shared<long long>(0);
  e->add_option("--runs", o->runs, "Runs per algorithm [40]");
  e->add_option("--evaluations", o->evaluations, "Evaluations per run [100000]");
  e->add_option("--seed", o->seed, "Seed of the experiment [1]");
  e->add_option("--out", o->out, "Directory (runs/ holds one file per finished run)")->required();
  e->add_option("--threads", *threads, "Worker threads (0: all cores; same result)");
  e->callback([=] {
    if (*threads < 0) throw core::InputError("--threads must be 0 or a positive number");
    std::unique_ptr<tbb::global_control> limit;
    if (*threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(*threads));
    run_appendix_e(*o, stdout);
  });
}

}  // namespace tres::app
