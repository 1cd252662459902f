// tres campaign: the paper's experiments, resumable, on one machine or over MPI ranks
// (src/experiments/campaign.hpp does the work).
#include <cstdint>
#include <memory>

#include <fmt/format.h>

#include "cli/algorithm_option.hpp"
#include "cli/commands.hpp"
#include "cli/platform_option.hpp"
#include "core/error.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "experiments/campaign.hpp"
#include "harness/adapt_algorithms.hpp"
#include "report/report.hpp"

namespace tres::cli {

using namespace experiments;

void add_campaign_command(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "The paper's experiments: every (case, algorithm, variant, replicate) as its own run "
      "directory, then the report. Run it again to continue; `mpirun -np K tres campaign ...` "
      "spreads the runs over K ranks with the same results");
  add_platform_option(*cmd, o->platform);
  cmd->add_option_function<std::string>(
      "--cases", [o](const std::string& cases) { o->cases = cases; },
      "The platform's named damage cases: a range (A-G), a list (B,C,F) or one [all]");
  cmd->add_option("--algorithms", o->algorithms,
                  fmt::format("all (the paper's six), or a comma-separated list of: {}. Each "
                              "runs on the cases the platform's design runs it on (the "
                              "hexapod's: the paper's); those after the paper on every case",
                              fmt::join(campaign_algorithms(), ", ")))
      ->capture_default_str();
  cmd->add_option("--replicates", o->replicates, "Runs per (case, algorithm, variant)")
      ->check(core::whole_number(1, experiments::kMaxReplicates))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Campaign directory (new, or the one to continue)")->required();
  cmd->add_option("--preset", o->preset, "paper | quick (as for tres adapt)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Campaign seed: every run's seed is derived from it")
      ->check(core::seed_number())
      ->capture_default_str();
  for (const harness::AlgorithmFlag& f : harness::algorithm_flags()) {
    if (!f.option.campaign) continue;
    const std::string flag = f.option.flag;
    add_algorithm_option(
        *cmd, f.option,
        fmt::format("{} runs only: {} (for smoke tests)", fmt::join(f.owners, ", "), f.option.help),
        [o, flag](harness::OptionValue value) { o->overrides.set(flag, std::move(value)); });
  }
  cmd->add_option("--threads", o->threads, "Worker threads per rank (0: all cores)")
      ->check(core::whole_number<long long>(0, core::kMaxThreads))
      ->capture_default_str();
  cmd->callback([o] {
    const core::ThreadCap threads_cap(o->threads);
    const Cluster cluster;
    const CampaignOutcome mine = run_campaign(*o, cluster);
    const std::size_t failed = cluster.sum(mine.failed);
    cluster.barrier();
    if (cluster.is_root()) {
      const report::ReportOutcome written = report::write_report({{o->out}, std::nullopt});
      fmt::print("report: {}\n", written.report.string());
      if (written.plotting_failure)
        fmt::print(stderr, "tres: figures not drawn: {}\n", *written.plotting_failure);
    }
    if (failed > 0)
      throw std::runtime_error(fmt::format(
          "{} runs failed (their logs are in {}/logs); run the same command again to retry them",
          failed, o->out));
  });
}

}  // namespace tres::cli
