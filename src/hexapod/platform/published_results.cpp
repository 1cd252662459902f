#include "hexapod/platform/published_results.hpp"

#include <limits>

namespace tres::hexapod {
namespace {

using platform::PublishedResults;
using platform::PublishedVariant;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::nullopt_t kNone = std::nullopt;
const PublishedVariant kTResilience{"t-resilience", std::nullopt};

PublishedResults paper() {
  PublishedResults p;
  p.source = "Koos, Cully & Mouret 2013: real robot, 5 replicates per cell, 10 in case G";
  // Table 2: CODA (ground truth) and SLAM (on-board estimate).
  p.reference = {{"A", {0.78, 0.75}}, {"B", {0.26, 0.17}}, {"C", {0.25, 0.26}},
                 {"D", {0.00, 0.00}}, {"E", {0.15, 0.04}}, {"F", {0.10, 0.16}}};
  p.ground_truth_name = "CODA";
  p.estimate_name = "SLAM";
  // Tables 3 (a) ratios, (b) differences in cm, and Table 6 p-values. Columns: local search
  // tests, time; policy search tests, time; self-modeling time, tests; reference gait.
  p.columns = {PublishedVariant{"local-search", "tests"},
               PublishedVariant{"local-search", "time"},
               PublishedVariant{"policy-gradient", "tests"},
               PublishedVariant{"policy-gradient", "time"},
               PublishedVariant{"self-modeling", "time"},
               PublishedVariant{"self-modeling", "tests"},
               std::nullopt};
  p.compared_cases = {"A", "B", "C", "D", "E", "F"};
  p.ratios = {{"A", {4.5, 2.5, 3.3, 4.5, 6.3, 19.0, 1.0}},
              {"B", {2.3, 2.2, 2.3, 2.3, kInf, 3.2, 2.3}},
              {"C", {2.8, 1.7, 2.8, 2.8, kInf, kInf, 1.8}},
              {"D", {1.4, 1.1, 2.1, 3.0, kInf, kInf, kInf}},
              {"E", {3.4, 2.8, kNone, kNone, kNone, kNone, 4.3}},
              {"F", {1.7, 1.3, kNone, kNone, kNone, kNone, 4.5}},
              {"global", {2.8, 2.0, 2.6, 2.9, kInf, kInf, 3.3}}};
  p.differences_cm = {{"A", {59, 45, 53, 59, 64, 72, -2}},
                      {"B", {34, 33, 34, 34, 63, 42, 35}},
                      {"C", {29, 18, 29, 29, 63, 74, 20}},
                      {"D", {9, 2, 16, 20, 38, 30, 30}},
                      {"E", {46, 42, kNone, kNone, kNone, kNone, 50}},
                      {"F", {18, 10, kNone, kNone, kNone, kNone, 35}},
                      {"global", {32, 26, 32, 32, 63, 57, 33}}};
  p.p_values = {{"A", {0.008, 0.008, 0.008, 0.008, 0.008, 0.008, 1.000}},
                {"B", {0.008, 0.016, 0.016, 0.016, 0.008, 0.008, 0.063}},
                {"C", {0.016, 0.151, 0.008, 0.008, 0.008, 0.008, 0.063}},
                {"D", {0.151, 0.548, 0.016, 0.087, 0.063, 0.008, 0.063}},
                {"E", {0.008, 0.008, kNone, kNone, kNone, kNone, 0.063}},
                {"F", {0.008, 0.063, kNone, kNone, kNone, kNone, 0.063}}};
  // Table 5 (appendix F) and Fig. 12, pooled over the cases where every algorithm ran; Fig.
  // 12 draws one bar per algorithm, each for its full run (about 20, 25, 250, 19 min).
  p.duration_cases = {"A", "B", "C", "D"};
  p.durations = {{{"local-search", "time"}, {20, 50}},
                 {{"local-search", "tests"}, {10, 25}},
                 {{"policy-gradient", "time"}, {25, 60}},
                 {{"policy-gradient", "tests"}, {13, 30}},
                 {{"self-modeling", "time"}, {25, 11}},
                 {{"self-modeling", "tests"}, {250, 25}},
                 {kTResilience, {19, 25}}};
  p.robot_minutes = {{{"local-search", "time"}, 8.5},
                     {{"policy-gradient", "time"}, 10.8},
                     {{"self-modeling", "tests"}, 3.6},
                     {kTResilience, 6.3}};
  p.robot_share_percent = {{{"self-modeling", "tests"}, 1}, {kTResilience, 29}};
  // Section 5.3 and Fig. 11 (case G, 10 replicates each).
  p.predefined = PublishedResults::Predefined{
      "Controllers learned for the robot without its two middle legs, on that robot and on the "
      "robot with its middle legs blocked (case G), against T-Resilience on the latter.",
      "G",
      0.47,
      0.28,
      0.41,
      5.4e-4,
      0.063};
  // Section 5.2: T-Resilience beats the reference gait in cases B-F, signed-rank p = 0.0625.
  p.signed_rank_p = 0.0625;
  p.notes.ground_truth = "the paper's CODA motion capture";
  p.notes.trajectories =
      "Paper: deviations of 10 to 20 cm from the x axis; the reference gait turns about a "
      "quarter turn in cases B, C and E, falls over in D and goes back and forth in F.";
  p.notes.medians =
      "The paper's medians (m), derived from Table 2 (CODA) and Table 3 (b) to about a "
      "centimetre (the paper states T-Resilience's as 30 to 65 cm in cases B-F)";
  p.notes.predefined =
      "Paper: medians 0.47 m (learned-for robot), 0.28 m (blocked legs; p = 5.4e-4), "
      "T-Resilience 0.41 m (p = 0.063 against the predefined ones).";
  p.notes.durations =
      "(as the paper: the cases where every algorithm ran). The paper also counts SLAM sensing "
      "time; our simulated robot's sensing costs nothing, so there is no sensing share. Paper: "
      "robot share 29% for T-Resilience, over 40% for local and policy search, 1% for "
      "self-modeling; robot time 6.3, 8.5, 10.8 and 3.6 min.";
  p.notes.signed_rank =
      "Paper: faster in every case B-F, p = 0.0625 (the smallest p-value 5 values allow).";
  return p;
}

}  // namespace

std::shared_ptr<const platform::PublishedResults> koos_2013() {
  static const auto results = std::make_shared<const PublishedResults>(paper());
  return results;
}

}  // namespace tres::hexapod
