// tres campaign: the paper's experiments, resumable, on one machine or over MPI ranks
// (src/app/campaign.hpp does the work).
#include <memory>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "app/campaign.hpp"
#include "app/commands.hpp"
#include "app/report/report.hpp"
#include "core/error.hpp"

namespace tres::app {

void add_campaign_command(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "The paper's experiments: every (case, algorithm, variant, replicate) as its own run "
      "directory, then the report. Run it again to continue; `mpirun -np K tres campaign ...` "
      "spreads the runs over K ranks with the same results");
  cmd->add_option("--cases", o->cases, "Damage cases: a range (A-G), a list (B,C,F) or one")
      ->capture_default_str();
  std::string names;
  for (const CampaignAlgorithm& a : kCampaignAlgorithms)
    names += fmt::format("{}{} ({})", names.empty() ? "" : ", ", a.name, a.cases);
  cmd->add_option("--algorithms", o->algorithms,
                  fmt::format("all, or a comma-separated list of: {}. Each runs on the cases "
                              "the paper ran it on",
                              names))
      ->capture_default_str();
  cmd->add_option("--replicates", o->replicates, "Runs per (case, algorithm, variant)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Campaign directory (new, or the one to continue)")->required();
  cmd->add_option("--preset", o->preset, "paper | quick (as for tres adapt)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Campaign seed: every run's seed is derived from it")
      ->capture_default_str();
  for (const CampaignOverride& knob : kCampaignOverrides) {
    std::optional<long long>& field = o->overrides.*knob.field;
    cmd->add_option_function<long long>(
        knob.flag, [&field](const long long& value) { field = value; },
        fmt::format("{} runs only: {} (overrides the preset or budget; for smoke tests)",
                    knob.algorithm, knob.what));
  }
  cmd->add_option("--threads", o->threads, "Worker threads per rank (0: all cores)")
      ->capture_default_str();
  cmd->callback([o] {
    if (o->threads < 0)
      throw core::InputError(
          fmt::format("--threads must be 0 (all cores) or a positive number (got {})", o->threads));
    std::unique_ptr<tbb::global_control> limit;
    if (o->threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(o->threads));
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

}  // namespace tres::app
