#pragma once
// Small text helpers shared by the report's writers: numbers or a dash, CSV rows, markdown
// tables.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace tres::report {

// A cell nobody ran: never written as 0.
inline constexpr const char* kMissing = "—";
// A ratio over a compared median <= 0 (the paper's Table 3).
inline constexpr const char* kUnbounded = "+++";

// `value` with `decimals` digits, or the dash.
inline std::string fixed(const std::optional<double>& value, int decimals) {
  if (!value) return kMissing;
  return fmt::format("{:.{}f}", *value, decimals);
}

// A ratio of medians: "+++" when infinite.
inline std::string ratio_text(const std::optional<double>& ratio) {
  if (!ratio) return kMissing;
  if (std::isinf(*ratio)) return kUnbounded;
  return fmt::format("{:.1f}", *ratio);
}

// A difference in cm, signed as in the paper ("+59", "-2").
inline std::string centimetres_text(const std::optional<double>& metres_or_cm, bool is_cm) {
  if (!metres_or_cm) return kMissing;
  const double cm = is_cm ? *metres_or_cm : *metres_or_cm * 100;
  return fmt::format("{:+.0f}", cm);
}

// A p-value: three significant digits (0.0625, not a rounded 0.062), scientific below 0.001.
inline std::string p_text(const std::optional<double>& p) {
  if (!p) return kMissing;
  if (*p < 0.001) return fmt::format("{:.1e}", *p);
  return fmt::format("{:.3g}", *p);
}

// Full precision for CSV files; empty for a missing value.
inline std::string csv_number(const std::optional<double>& value) {
  if (!value) return "";
  if (std::isinf(*value)) return *value > 0 ? kUnbounded : "-inf";
  return fmt::format("{}", *value);
}

inline std::string csv_row(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    if (fields[i].find_first_of(",\"\n") == std::string::npos) {
      line += fields[i];
      continue;
    }
    line += '"';
    for (char c : fields[i]) line += c == '"' ? std::string("\"\"") : std::string(1, c);
    line += '"';
  }
  return line + '\n';
}

inline std::string markdown_table(const std::vector<std::string>& header,
                                  const std::vector<std::vector<std::string>>& rows) {
  const auto row_text = [](const std::vector<std::string>& cells) {
    std::string line = "|";
    for (const std::string& c : cells) line.append(" ").append(c).append(" |");
    return line + '\n';
  };
  std::string text = row_text(header);
  std::vector<std::string> rule(header.size(), "---");
  text += row_text(rule);
  for (const auto& row : rows) text += row_text(row);
  return text;
}

}  // namespace tres::report
