// tres experiment: the paper's validation experiments (appendix E: src/experiments/appendix_e.hpp).
#include <memory>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "experiments/appendix_e.hpp"

namespace tres::cli {

using namespace experiments;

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
  e->add_option("--runs", o->runs, "Runs per algorithm [40]")
      ->check(core::whole_number<long long>(1, kMaxAppendixERuns));
  e->add_option("--evaluations", o->evaluations, "Evaluations per run [100000]")
      ->check(core::whole_number<long long>(1, kMaxAppendixEEvaluations));
  e->add_option("--seed", o->seed, "Seed of the experiment [1]")->check(core::seed_number());
  e->add_option("--out", o->out, "Directory (runs/ holds one file per finished run)")->required();
  e->add_option("--threads", *threads, "Worker threads (0: all cores; same result)")
      ->check(core::whole_number<long long>(0, core::kMaxThreads));
  e->callback([=] {
    const core::ThreadCap threads_cap(*threads);
    run_appendix_e(*o, stdout);
  });
}

}  // namespace tres::cli
