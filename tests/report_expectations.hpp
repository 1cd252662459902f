#pragma once
// What every complete report holds, checked the same way for a synthetic campaign
// (report_test.cpp) and a real one (campaign_test.cpp).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "report/report.hpp"

namespace tres::report {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// Every table (CSV) and every figure (PNG and SVG, embedded in report.md) under `root`.
inline void expect_every_table_and_figure(const ReportOutcome& outcome,
                                          const std::filesystem::path& root) {
  ASSERT_FALSE(outcome.plotting_failure) << *outcome.plotting_failure;
  EXPECT_EQ(outcome.report, root / "report.md");
  EXPECT_GT(std::filesystem::file_size(outcome.report), 1000u);
  ASSERT_EQ(outcome.tables.size(), 8u);
  for (const auto& table : outcome.tables) {
    const std::string text = read_text(table);
    const auto rows = std::count(text.begin(), text.end(), '\n');
    // A header and rows; the list of unfinished runs may hold its header only.
    EXPECT_GE(rows, table.filename() == "unfinished.csv" ? 1 : 2) << table;
  }
  const std::string report = read_text(outcome.report);
  for (const char* name : {"fig9_trajectories", "fig10_distances", "fig11_predefined", "fig12_time",
                           "pareto_fronts"}) {
    for (const char* extension : {".png", ".svg"}) {
      const std::filesystem::path figure = root / "figures" / (std::string(name) + extension);
      ASSERT_TRUE(std::filesystem::exists(figure)) << figure;
      EXPECT_GT(std::filesystem::file_size(figure), 1000u) << figure;
    }
    EXPECT_NE(report.find(std::string("figures/") + name + ".png"), std::string::npos) << name;
  }
  EXPECT_GT(std::filesystem::file_size(root / "figures" / "plot.py"), 1000u);
}

}  // namespace tres::report
