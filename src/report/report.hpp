#pragma once
// `tres report DIR...`: the paper's tables and figures (sections 4.4-5.4, appendices F and G)
// from the run directories of one or more campaigns alone. Writes, next to the report file:
//   report.md          the tables, the figures and the paper's own numbers beside ours
//   tables/*.csv       every table, machine-readable
//   figures/data/*     what the figures are drawn from (JSON), computed here in C++
//   figures/plot.py    the plotting script (embedded in the binary at build time)
//   figures/*.png|svg  drawn by matplotlib
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "report/analysis.hpp"
#include "report/campaign.hpp"

namespace tres::report {

inline constexpr const char* kDefaultPython = "/usr/bin/python3";  // Debian's, with matplotlib

struct ReportOptions {
  std::vector<std::filesystem::path> campaigns;  // one or more; their runs make one report
  std::optional<std::filesystem::path> out;      // the report file; default campaigns[0]/report.md
  std::string python = kDefaultPython;
};

// One figure of the report: drawn, or why not (no data, or matplotlib unavailable).
struct FigureStatus {
  std::string name;  // file stem under figures/, e.g. "fig10_distances"
  bool has_data = false;
  bool drawn = false;
  std::string note;  // why there is no data
};

struct ReportOutcome {
  std::filesystem::path report;
  std::vector<std::filesystem::path> tables;
  std::vector<FigureStatus> figures;
  Analysis analysis;
  std::size_t runs = 0, unfinished = 0, unreadable = 0;
  std::optional<std::string> plotting_failure;  // matplotlib missing or the script failed
};

// Writes everything (the tables even when the figures cannot be drawn). Throws
// core::InputError for a missing campaign directory or one without finished runs, a run
// found twice, or several directories without `out`.
ReportOutcome write_report(const ReportOptions& options);

// Pieces, each used by write_report (declared for the tests).
std::vector<std::filesystem::path> write_tables(const Campaign& campaign, const Analysis& a,
                                                const std::filesystem::path& directory);
// Writes figures/data/*.json and figures/plot.py; returns the figures there is data for.
std::vector<FigureStatus> write_figure_data(const Campaign& campaign, const Analysis& a,
                                            const std::filesystem::path& figures);
// Runs plot.py; marks the figures drawn. Returns the failure's message, if any.
std::optional<std::string> draw_figures(const std::string& python,
                                        const std::filesystem::path& figures,
                                        std::vector<FigureStatus>& status);
std::string markdown(const Campaign& campaign, const Analysis& a,
                     const std::vector<FigureStatus>& figures, const std::string& command);

// A group's title as its runs' platform names the case ("Middle left leg not powered (case
// B)"), or the damage.
std::string group_title(const Analysis& a, const std::string& group);

}  // namespace tres::report
