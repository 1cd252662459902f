// tres report DIR...: the paper's tables and figures from a campaign's run directories.
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "report/report.hpp"

namespace tres::cli {

void add_report_command(CLI::App& app) {
  auto options = std::make_shared<report::ReportOptions>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Tables 2, 3, 5, 6 and Figs. 9-12 of the paper, and the Pareto fronts, from the run "
      "directories under DIR (or several DIRs, one report): writes report.md, tables/*.csv and "
      "figures/");
  cmd->add_option("dir", options->campaigns,
                  "Campaign directories: run directories as DIR/<run>/ or DIR/<folder>/<run>/")
      ->required();
  cmd->add_option("--out", *out,
                  "The report file (default DIR/report.md; required with several DIRs); tables/ "
                  "and figures/ go next to it");
  cmd->add_option("--python", options->python,
                  "Python interpreter with matplotlib (Debian's python3-matplotlib)")
      ->capture_default_str();
  cmd->callback([options, out] {
    if (!out->empty()) options->out = *out;
    const report::ReportOutcome outcome = report::write_report(*options);
    fmt::print("report: {} ({} finished runs, {} unfinished, {} unreadable; {} tables)\n",
               outcome.report.string(), outcome.runs, outcome.unfinished, outcome.unreadable,
               outcome.tables.size());
    for (const report::FigureStatus& f : outcome.figures)
      fmt::print("  {:<18} {}\n", f.name, f.drawn ? "drawn" : f.has_data ? "NOT DRAWN" : f.note);
    // The tables are written; the missing figures are a failure (exit 1).
    if (outcome.plotting_failure) throw std::runtime_error(*outcome.plotting_failure);
  });
}

}  // namespace tres::cli
