#include <array>
#include <cmath>
#include <type_traits>
#include <variant>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "hexapod/candidate_model.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/self_modeling.hpp"
#include "hexapod/simulated_robot.hpp"
#include "self_modeling/self_modeling.hpp"

namespace tres {
namespace {

// The type boundary: what the algorithm gets from the robot has no ground truth in it.
template <class T>
concept HasTruth = requires(T t) {
  t.trace;
}
|| requires(T t) {
  t.samples;
};
static_assert(!HasTruth<adaptation::ActionMeasurement>);
static_assert(!HasTruth<hexapod::ActionReading>);
static_assert(std::is_same_v<decltype(std::declval<hexapod::SimulatedRobot&>().act(0, 0)),
                             hexapod::ActionReading>);
template <class T>
concept HandsOutTruth = requires(T t) {
  t.ground_truth();
}
|| requires(T t) {
  t.log();
}
|| requires(T t) {
  t.robot();
};
static_assert(!HandsOutTruth<hexapod::HexapodActionRobot>);
static_assert(!HandsOutTruth<hexapod::SimulatedRobot>);

hexapod::SelfModelingSettings tiny(std::size_t actions, std::size_t generations) {
  hexapod::SelfModelingSettings s = hexapod::self_modeling_settings(self_modeling::Budget::tests);
  s.params.actions = actions;
  s.params.generations_per_action = generations;
  s.params.model_population = 12;
  s.params.controller_population = 6;
  s.params.controller_generations = 2;
  return s;
}

struct RunOutput {
  self_modeling::Result result;
  std::size_t robot_actions = 0, robot_trials = 0;
};

RunOutput run_once(const hexapod::SelfModelingSettings& s, const hexapod::Damage& damage,
                   std::uint64_t seed, hexapod::AccelerometerSpec accelerometer = {}) {
  hexapod::GroundTruthLog truth;
  hexapod::SimulatedRobot robot(hexapod::paper_hexapod(), damage, seed, truth, {}, {},
                                accelerometer);
  hexapod::HexapodRobot gait(robot);
  hexapod::HexapodActionRobot actions(robot, s.schedule);
  RunOutput r{hexapod::run_self_modeling(s, seed, gait, actions)};
  r.robot_actions = truth.actions().size();
  r.robot_trials = truth.trials().size();
  return r;
}

TEST(SelfModeling, ActionBudgetIsExact) {
  const RunOutput r = run_once(tiny(3, 2), hexapod::named_damage('B'), 5);
  EXPECT_EQ(r.result.action_trials, 3u);
  EXPECT_EQ(r.result.actions.size(), 3u);
  EXPECT_EQ(r.robot_actions, 3u);
  EXPECT_EQ(r.result.gait_trials, 1u);
  EXPECT_EQ(r.robot_trials, 1u);
  EXPECT_EQ(r.result.gait_trial_id, 4u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r.result.actions[i].trial_id, i + 1);
  EXPECT_EQ(self_modeling::paper_params(self_modeling::Budget::tests).actions, 25u);
  EXPECT_EQ(self_modeling::paper_params(self_modeling::Budget::time).actions, 11u);
}

TEST(SelfModeling, SameRunWithOneOrTwoThreads) {
  auto once = [](std::size_t threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return run_once(tiny(2, 3), hexapod::named_damage('E'), 9).result;
  };
  const self_modeling::Result a = once(1), b = once(2);
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.model_error, b.model_error);
  EXPECT_EQ(a.controller, b.controller);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (std::size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_EQ(a.actions[i].action, b.actions[i].action);
    EXPECT_EQ(a.actions[i].measurement.orientation->roll,
              b.actions[i].measurement.orientation->roll);
  }
  EXPECT_EQ(a.measurement.performance, b.measurement.performance);
}

// The fast path (a template edited in memory) against MuJoCo's compiler on the same
// parameters: same bodies, masses, inertias, heights and the same predicted readings.
TEST(CandidateModel, EditEqualsCompiledModel) {
  const hexapod::CandidateModels models(hexapod::paper_hexapod());
  hexapod::CandidateParameters c;
  c.legs[0].tibia = 0.5;  // shortened tibia
  c.legs[1].femur = 0.0;  // leg 1 lost from the femur on
  c.legs[2].tibia = 0.0;  // leg 2 without tibia
  c.legs[3].femur = 1.5;  // longer femur
  c.legs[4].motor_works = {true, false, true};
  c.legs[5].tibia = 1.25;
  const hexapod::CandidateModel edited = models.edit(c), compiled = models.compile(c);
  EXPECT_DOUBLE_EQ(edited.standing_height(), compiled.standing_height());
  EXPECT_EQ(edited.active_contact_pairs(), compiled.active_contact_pairs());
  const auto eb = edited.bodies(), cb = compiled.bodies();
  ASSERT_EQ(eb.size(), cb.size());
  for (std::size_t b = 0; b < eb.size(); ++b) {
    EXPECT_EQ(eb[b].name, cb[b].name);
    EXPECT_NEAR(eb[b].mass, cb[b].mass, 1e-12) << eb[b].name;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(eb[b].com[k], cb[b].com[k], 1e-9) << eb[b].name;
    for (int k = 0; k < 9; ++k)
      EXPECT_NEAR(eb[b].inertia[k], cb[b].inertia[k], 1e-9 * (1 + std::abs(cb[b].inertia[k])))
          << eb[b].name << " inertia " << k;
  }
  std::vector<int> all(hexapod::kActions);
  for (int a = 0; a < hexapod::kActions; ++a) all[a] = a;
  const auto pe = edited.predict(all), pc = compiled.predict(all);
  for (int a = 0; a < hexapod::kActions; ++a) {
    ASSERT_TRUE(pe[a] && pc[a]) << hexapod::action_name(a);
    EXPECT_NEAR(pe[a]->roll, pc[a]->roll, 1e-4) << hexapod::action_name(a);
    EXPECT_NEAR(pe[a]->pitch, pc[a]->pitch, 1e-4) << hexapod::action_name(a);
  }
  const auto re = edited.simulate(hexapod::reference_gait());
  const auto rc = compiled.simulate(hexapod::reference_gait());
  EXPECT_NEAR(std::get<hexapod::Rollout>(re).x_displacement,
              std::get<hexapod::Rollout>(rc).x_displacement, 2e-3);
}

TEST(CandidateModel, CanonicalGenomeForgetsWhatDoesNotExist) {
  std::vector<int> a = hexapod::nominal_candidate_genome(), b = a;
  a[0] = 0, b[0] = 0;  // leg 0 femur deleted
  a[1] = 5, b[1] = 2;  // ... so its tibia length does not matter
  a[3] = 1, b[3] = 0;  // ... nor its j1 motor
  EXPECT_NE(a, b);
  EXPECT_EQ(hexapod::canonical_candidate_genome(a), hexapod::canonical_candidate_genome(b));
  b[2] = 0;  // the hip motor still matters
  EXPECT_NE(hexapod::canonical_candidate_genome(a), hexapod::canonical_candidate_genome(b));
}

// A leg pushing down tilts the body; the robot without that leg stays level, and the
// candidate without that leg predicts it.
TEST(CandidateModel, PredictsTheTiltOfPushingDownAndItsAbsence) {
  const hexapod::CandidateModels models(hexapod::paper_hexapod());
  const int push_leg2 = 2 * hexapod::kActionsPerLeg + 1;  // leg 2, (1,b)
  hexapod::CandidateParameters lost;
  lost.legs[2].femur = 0;
  const auto nominal = models.edit({}).predict(std::vector<int>{push_leg2});
  const auto without = models.edit(lost).predict(std::vector<int>{push_leg2});
  ASSERT_TRUE(nominal[0] && without[0]);
  EXPECT_GT(std::hypot(nominal[0]->roll, nominal[0]->pitch), 0.05);
  EXPECT_LT(std::hypot(without[0]->roll, without[0]->pitch), 0.01);
  hexapod::GroundTruthLog truth;
  hexapod::SimulatedRobot robot(hexapod::paper_hexapod(), hexapod::parse_damage("lose:2"), 1, truth,
                                {}, {}, hexapod::AccelerometerSpec::ideal());
  const hexapod::ActionReading r = robot.act(push_leg2, 1);
  ASSERT_TRUE(r.orientation);
  EXPECT_NEAR(r.orientation->roll, without[0]->roll, 0.01);
  EXPECT_NEAR(r.orientation->pitch, without[0]->pitch, 0.01);
}

// A noise-free robot that is one of the candidate models: its readings are that model's
// predictions, so the family holds the exact answer and what is tested is the search.
class CandidateRobot final : public adaptation::ActionRobot {
 public:
  CandidateRobot(const self_modeling::ModelFamily& family, self_modeling::ModelGenome truth)
      : family_(&family), truth_(std::move(truth)) {}
  std::size_t action_count() const override { return family_->action_count(); }
  adaptation::ActionMeasurement act(std::size_t action, std::uint64_t) override {
    const std::array<std::size_t, 1> one = {action};
    return {family_->predict(truth_, one)[0], "", 1.0};
  }

 private:
  const self_modeling::ModelFamily* family_;
  self_modeling::ModelGenome truth_;
};

// Leg 2 removed, on a robot whose physics are the candidates' own: the answer is in the family
// and 1 gene away from the initial model. 10 actions x 10 generations of 24 models (the
// paper: 25 x 80 of 36). Measured at these sizes: seeds 1, 2 and 4 find leg 2 removed, seed 3
// keeps it with all three motors off (readings within 4e-5 rad^2 of the answer).
TEST(SelfModeling, IdentifiesARemovedLegInAShortRun) {
  const hexapod::CandidateModels models(hexapod::paper_hexapod());
  const hexapod::HexapodModelFamily family(models);
  constexpr int kLost = 2;
  self_modeling::ModelGenome truth = family.initial_model();
  truth[kLost * hexapod::kModelGenesPerLeg] = 0;  // femur length 0: the leg is gone
  CandidateRobot robot(family, truth);
  hexapod::GroundTruthLog log;
  hexapod::SimulatedRobot gait_robot(hexapod::paper_hexapod(), hexapod::parse_damage("lose:2"), 1,
                                     log);
  hexapod::HexapodRobot gait(gait_robot);
  hexapod::SelfModelingSettings s = tiny(10, 10);
  s.params.model_population = 24;
  const self_modeling::Result r = self_modeling::run(s.params, family, robot, gait, 1);
  const hexapod::CandidateParameters chosen = hexapod::candidate_from_genome(r.model);
  for (int leg = 0; leg < hexapod::kLegs; ++leg)
    EXPECT_EQ(chosen.legs[leg].tibia_present(), leg != kLost) << "leg " << leg;
  EXPECT_LT(r.model_error, 1e-4);
}

}  // namespace
}  // namespace tres
