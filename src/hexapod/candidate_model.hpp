#pragma once
// The family of candidate self-models of the paper's appendix D.3 (Bongard's self-modeling):
// per leg the length of the femur ("middle part") and of the tibia ("terminal part") as a
// factor in {0, 0.5, 0.75, 1, 1.25, 1.5} of the original, and whether each of its three
// motors works; 5 genes per leg, 30 in all, stored leg by leg (femur, tibia, j0, j1, j2). A
// length of 0 deletes the part and what hangs on it (a femur of 0 deletes the tibia too).
//
// Candidates are built by editing one compiled MuJoCo model (every part present) rather than
// by compiling MJCF: a deleted part keeps its body but becomes massless and loses its floor
// contact pair, so its joint (armature only) is decoupled from the rest; a motor that does not
// work gets a gear of 0. tests/self_modeling_test.cpp checks the edit against the model MuJoCo
// compiles from candidate_mjcf for the same parameters.
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexapod/description.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/one_leg_action.hpp"

namespace tres::hexapod {

inline constexpr int kModelGenesPerLeg = 5;
inline constexpr int kModelGenes = kModelGenesPerLeg * kLegs;
inline constexpr std::array<double, 6> kLengthFactors = {0.0, 0.5, 0.75, 1.0, 1.25, 1.5};
inline constexpr int kNominalLengthLevel = 3;  // factor 1

struct LegModel {
  double femur = 1.0, tibia = 1.0;  // length factors
  std::array<bool, kJointsPerLeg> motor_works{true, true, true};
  bool femur_present() const { return femur > 0; }
  bool tibia_present() const { return femur > 0 && tibia > 0; }
};

struct CandidateParameters {
  std::array<LegModel, kLegs> legs;
  bool operator==(const CandidateParameters&) const = default;
};

// Number of levels of each gene (6 for lengths, 2 for motors).
std::vector<int> candidate_gene_levels();
// The undamaged robot: every length at level 3 (factor 1), every motor working.
std::vector<int> nominal_candidate_genome();
// Throws core::InputError unless the genome has 30 genes within their levels.
CandidateParameters candidate_from_genome(std::span<const int> genome);
// The same model with the genes of deleted parts (and of their motors) set to their nominal
// values, so that models that differ only there compare equal, and a lost leg is one gene
// away from the undamaged robot.
std::vector<int> canonical_candidate_genome(std::span<const int> genome);

// MJCF of a candidate, deleted parts left out; names as hexapod_mjcf, floor contact pairs on
// every segment. The reference the edited models are checked against.
std::string candidate_mjcf(const RobotDescription& robot, const CandidateParameters& candidate,
                           const MujocoSettings& settings);

// Mass, centre of mass and inertia (about the centre of mass, in the body's frame) of one
// named body, for comparing models.
struct BodySummary {
  std::string name;
  double mass = 0;
  std::array<double, 3> com{};
  std::array<double, 9> inertia{};  // row-major
};

// One candidate as a MuJoCo model: owns its (edited or compiled) mjModel, read-only after
// construction, so every method is thread-safe.
class CandidateModel {
 public:
  ~CandidateModel();
  CandidateModel(CandidateModel&&) noexcept;
  CandidateModel& operator=(CandidateModel&&) noexcept;

  // What the noise-free accelerometer of this model reads after each action (one_leg_action
  // ids); an entry is empty when the simulation failed. Settles once for all the actions.
  std::vector<std::optional<BodyOrientation>> predict(std::span<const int> actions) const;
  // One 3 s controller trial in this model.
  RolloutOutcome simulate(const Controller& controller) const;

  std::vector<BodySummary> bodies() const;  // bodies with mass, by name
  double standing_height() const;
  int active_contact_pairs() const;

 private:
  friend class CandidateModels;
  CandidateModel(mjModel_* model, BodyPlan plan, MujocoSettings settings, ActionSchedule schedule);
  mjModel_* model_ = nullptr;
  BodyPlan plan_;
  MujocoSettings settings_;
  ActionSchedule schedule_;
};

// Builds candidates from one compiled template. Thread-safe.
class CandidateModels {
 public:
  explicit CandidateModels(const RobotDescription& robot, MujocoSettings settings = {},
                           ActionSchedule schedule = {});
  ~CandidateModels();
  CandidateModels(const CandidateModels&) = delete;
  CandidateModels& operator=(const CandidateModels&) = delete;

  // A copy of the template edited to the candidate's parameters (the fast path).
  CandidateModel edit(const CandidateParameters& candidate) const;
  // The candidate compiled from candidate_mjcf (slow; the reference for tests).
  CandidateModel compile(const CandidateParameters& candidate) const;

  const ActionSchedule& schedule() const { return schedule_; }

 private:
  RobotDescription robot_;
  MujocoSettings settings_;
  ActionSchedule schedule_;
  mjModel_* template_ = nullptr;
};

}  // namespace tres::hexapod
