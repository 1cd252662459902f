#include <cmath>
#include <cstring>
#include <optional>
#include <thread>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include "core/rng.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "stats/descriptive.hpp"

namespace tres::hexapod {
namespace {

const Rollout& rollout(const RolloutOutcome& outcome) {
  if (const auto* d = std::get_if<Divergence>(&outcome)) ADD_FAILURE() << "diverged: " << d->reason;
  return std::get<Rollout>(outcome);
}

bool same_bits(const Rollout& a, const Rollout& b) {
  return std::memcmp(&a.trajectory, &b.trajectory, sizeof a.trajectory) == 0 &&
         a.contacts == b.contacts &&
         std::memcmp(&a.x_displacement, &b.x_displacement, sizeof(double)) == 0;
}

TEST(SelfModel, ReferenceGaitWalksForwardUpright) {
  const MujocoHexapod self_model(paper_hexapod());
  const Rollout& r = rollout(self_model.simulate(reference_gait()));
  EXPECT_GT(r.x_displacement, 0.4);
  EXPECT_LT(r.x_displacement, 0.9);
  EXPECT_FALSE(r.fell());
  // A tripod gait: every leg is on the floor part of the time, and off it part of the time.
  for (double duty : duty_factors(r.contacts)) {
    EXPECT_GT(duty, 0.1);
    EXPECT_LT(duty, 0.9);
  }
}

TEST(SelfModel, SameControllerSameBitsInAnyThread) {
  const MujocoHexapod self_model(paper_hexapod());
  const Controller c = random_controller(11);
  const Rollout first = rollout(self_model.simulate(c));
  EXPECT_TRUE(same_bits(first, rollout(self_model.simulate(c))));
  std::vector<Rollout> from_threads(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] { from_threads[t] = std::get<Rollout>(self_model.simulate(c)); });
  for (auto& t : threads) t.join();
  for (const Rollout& r : from_threads) EXPECT_TRUE(same_bits(first, r));
}

// The criterion the default step was chosen by (docs/self-model.md): among 200 random
// controllers that stay upright with both steps, the displacement correlates at least 0.99
// with a 0.5 ms step. A trial that tips over is chaotic, which one step may see and another
// not, so those are left out, as `tres validate timestep` does.
TEST(SelfModel, AnswerDoesNotDependOnTheTimeStep) {
  const MujocoHexapod chosen(paper_hexapod());
  MujocoSettings fine;
  fine.timestep = 0.0005;
  const MujocoHexapod reference(paper_hexapod(), {}, fine);
  constexpr int kControllers = 200;
  std::vector<std::optional<double>> a(kControllers), b(kControllers);
  tbb::parallel_for(0, kControllers, [&](int i) {
    const Controller c = random_controller(core::derive_seed(1, i));
    const RolloutOutcome coarse_outcome = chosen.simulate(c), exact_outcome = reference.simulate(c);
    const Rollout& coarse = rollout(coarse_outcome);
    const Rollout& exact = rollout(exact_outcome);
    if (!coarse.fell()) a[i] = coarse.x_displacement;
    if (!exact.fell()) b[i] = exact.x_displacement;
  });
  std::vector<double> upright_a, upright_b;
  for (int i = 0; i < kControllers; ++i)
    if (a[i] && b[i]) {
      upright_a.push_back(*a[i]);
      upright_b.push_back(*b[i]);
    }
  EXPECT_GE(upright_a.size(), 190u);
  EXPECT_GE(stats::pearson(upright_a, upright_b), 0.99);
}

// An engine whose body state turns to NaN after a while: the trial runner must say so.
struct ExplodingPhysics {
  int steps = 0;
  double joint_angle(int) const { return 0; }
  void drive(int, double, double) {}
  void step() { ++steps; }
  BodyState body_state() const { return {{steps > 300 ? std::nan("") : 0.0, 0, 0.17}, 0, 1, 0}; }
  std::array<double, 4> body_quaternion() const { return {1, 0, 0, 0}; }
  bool foot_touches_floor(int) const { return true; }
  bool body_touches_floor() const { return false; }
  double timestep() const { return 0.005; }
  const char* failure() const { return nullptr; }
};

TEST(SelfModel, ABlowUpIsReportedAsSuchNeverAsANumber) {
  ExplodingPhysics physics;
  const RolloutOutcome outcome =
      run_trial(physics, plan_body(paper_hexapod(), {}), reference_gait());
  ASSERT_TRUE(std::holds_alternative<Divergence>(outcome));
  EXPECT_EQ(std::get<Divergence>(outcome).reason, "non-finite body state");
  EXPECT_GT(std::get<Divergence>(outcome).time, 0.0);
}

TEST(SelfModel, DamagedModelCompilesWithoutTheLostLeg) {
  const MujocoHexapod damaged(paper_hexapod(), parse_damage("F"));
  EXPECT_EQ(damaged.mjcf().find("leg1_"), std::string::npos);
  EXPECT_EQ(damaged.mjcf().find("leg5_"), std::string::npos);
  EXPECT_NE(damaged.mjcf().find("leg0_foot"), std::string::npos);
  const Rollout& r = rollout(damaged.simulate(reference_gait()));
  for (int step = 0; step < kControlSteps; ++step) EXPECT_EQ(r.contacts[1][step], 0);
}

}  // namespace
}  // namespace tres::hexapod
