#include "report/report.hpp"

#include <map>

#include <fmt/format.h>

#include "core/error.hpp"
#include "harness/run_directory.hpp"
#include "platforms/platforms.hpp"

namespace tres::report {

using harness::write_atomically;

namespace fs = std::filesystem;

std::string group_title(const Analysis& a, const std::string& group) {
  const auto title = a.titles.find(group);
  return title == a.titles.end() ? group : title->second;
}

ReportOutcome write_report(const ReportOptions& options) {
  if (options.campaigns.size() > 1 && !options.out)
    throw core::InputError(
        "several campaign directories make one report: say where it goes with --out FILE");
  const Campaign campaign = read_campaign(options.campaigns);
  ReportOutcome outcome;
  outcome.report = options.out ? *options.out : options.campaigns.front() / "report.md";
  const fs::path root = outcome.report.has_parent_path() ? outcome.report.parent_path() : ".";
  outcome.analysis = analyze(campaign);
  outcome.runs = campaign.runs.size();
  outcome.unfinished = campaign.unfinished.size();
  outcome.unreadable = campaign.unreadable.size();
  outcome.tables = write_tables(campaign, outcome.analysis, root / "tables");
  outcome.figures = write_figure_data(campaign, outcome.analysis, root / "figures");
  outcome.plotting_failure = draw_figures(options.python, root / "figures", outcome.figures);
  std::string command = "tres report";
  for (const fs::path& dir : options.campaigns) command += fmt::format(" {}", dir.string());
  if (options.out) command += fmt::format(" --out {}", options.out->string());
  write_atomically(outcome.report, markdown(campaign, outcome.analysis, outcome.figures, command));
  return outcome;
}

}  // namespace tres::report
