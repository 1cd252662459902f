#pragma once
// What adapt.cpp's run takes from the other files of tres adapt (internal): config.json's text
// and a resumed run's configuration (run_config.cpp), and the ground truth the harness scores
// after the run (ground_truth.cpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adaptation/journal.hpp"
#include "adaptation/robot.hpp"
#include "harness/adapt.hpp"
#include "harness/run_format.hpp"
#include "platform/platform.hpp"

namespace tres::harness::detail {

// config.json's text for `c`.
std::string config_text(const AdaptConfig& c);
// The configuration of the run in `dir` (--resume), which must be an unfinished run directory;
// throws core::InputError naming --resume.
AdaptConfig read_run_directory(const std::filesystem::path& dir);

struct GroundTruth {
  bool known = false;  // false for a robot the harness cannot simulate
  platform::TrueTrial chosen, reference;
  std::optional<std::vector<BestSoFar>> best_so_far;
};

TrueTrialRecord record_of(const platform::TrueTrial& trial);
GroundTruth ground_truth(const platform::Platform& platform,
                         const std::optional<platform::RobotSpec>& robot,
                         const adaptation::Parameters& chosen, std::uint64_t chosen_trial);
void score_candidates(const platform::Platform& platform,
                      const std::optional<platform::RobotSpec>& robot,
                      const std::string& learned_on,
                      std::optional<std::vector<Candidate>>& candidates);
std::optional<std::vector<BestSoFar>> score_best_so_far(
    const platform::Platform& platform, const std::optional<platform::RobotSpec>& robot,
    const std::vector<adaptation::JournalEntry>& trials);

}  // namespace tres::harness::detail
