#include "app/report/report.hpp"

#include <map>

#include <fmt/format.h>

#include "app/run_directory.hpp"
#include "core/error.hpp"

namespace tres::app::report {

namespace fs = std::filesystem;

std::string group_title(const std::string& group) {
  static const std::map<std::string, std::string> titles = {
      {"A", "Undamaged robot (case A)"},
      {"B", "Middle left leg not powered (case B)"},
      {"C", "Front right leg shortened by half (case C)"},
      {"D", "Hind right leg lost (case D)"},
      {"E", "Middle right leg lost (case E)"},
      {"F", "Middle right and front left legs lost (case F)"},
      {"G", "Middle legs blocked (case G)"}};
  const auto title = titles.find(group);
  return title == titles.end() ? group : title->second;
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

}  // namespace tres::app::report
