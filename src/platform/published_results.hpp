#pragma once
// What a platform's published experiments measured, for the report to print beside a
// campaign's own numbers (the hexapod's: Koos, Cully & Mouret 2013). The platform writes it,
// the report reads it; a platform without published results gives none, and the report then
// prints no published column.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tres::platform {

// An algorithm with its budget, as a campaign's variants name them ("local-search", "time").
struct PublishedVariant {
  std::string algorithm;
  std::optional<std::string> budget;
  auto operator<=>(const PublishedVariant&) const = default;
};

struct PublishedResults {
  // Who measured it and how, for the report's header ("Koos, Cully & Mouret 2013: real
  // robot, 5 replicates per cell, 10 in case G").
  std::string source;

  // The reference gait in each named case: ground truth and on-board estimate [m], as the
  // instruments named here measured them ("CODA", "SLAM").
  std::map<std::string, std::pair<double, double>> reference;
  std::string ground_truth_name, estimate_name;

  // The comparison tables: a row per case in `compared_cases` (and "global", the median over
  // them), a cell per column of `columns` (nullopt: the reference gait). A cell not run is
  // nullopt; a compared median <= 0 is +infinity.
  std::vector<std::optional<PublishedVariant>> columns;
  std::vector<std::string> compared_cases;
  using Row = std::vector<std::optional<double>>;
  std::map<std::string, Row> ratios, differences_cm, p_values;

  // The cases every algorithm ran in, which durations are pooled over.
  std::vector<std::string> duration_cases;
  struct Duration {
    double minutes = 0, trials = 0;  // medians
  };
  std::map<PublishedVariant, Duration> durations;
  std::map<PublishedVariant, double> robot_minutes, robot_share_percent;  // medians

  // Controllers learned beforehand for a damage, on that damage and on `blocked_case`.
  struct Predefined {
    std::string design;  // the experiment in the platform's words, one sentence
    std::string blocked_case;
    double learned_median = 0, damaged_median = 0, t_resilience_median = 0;
    double p_learned_vs_damaged = 0, p_t_resilience_vs_predefined = 0;
  };
  std::optional<Predefined> predefined;

  // T-Resilience against the reference gait over the damaged cases, signed-rank test.
  std::optional<double> signed_rank_p;

  // What the publication says beside each of the report's sections, in its words.
  struct Notes {
    std::string ground_truth;  // how it measured distance ("the paper's CODA motion capture")
    std::string trajectories, medians, predefined, durations, signed_rank;
  };
  Notes notes;
};

}  // namespace tres::platform
