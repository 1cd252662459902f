// Measures how short a segment may be made before a simulator gives up: for each segment of
// each leg and each factor, a trial of a few controllers on the ODE robot (the damaged robot)
// and on a MuJoCo model of the same body (what `tres model --damage` builds), each in a child
// process, since ODE's failed assertions abort the process. It prints one line per case:
// ok (a rollout), diverged (the simulation's own divergence check fired: an error message,
// not a crash) or crashed (a signal). The lower bound of `shorten` (hexapod/damage.hpp) was
// chosen from its output. Legs 0 and 3 (a right and a left one) unless --all-legs:
//   build/tres_shorten_bound [--all-legs] [factors...]
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "hexapod/controller.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/ode_robot.hpp"

namespace {

using namespace tres::hexapod;

enum Engine { ode, mujoco };

// Exit status of the child: 0 every rollout finished, 1 one diverged.
int trial_in_child(Engine engine, const Damage& damage) {
  const std::vector<Controller> controllers = {reference_gait(), random_controller(1),
                                               random_controller(2)};
  for (const Controller& c : controllers) {
    const RolloutOutcome outcome = engine == ode
                                       ? OdeHexapod(paper_hexapod(), damage).simulate(c)
                                       : MujocoHexapod(paper_hexapod(), damage).simulate(c);
    if (std::holds_alternative<Divergence>(outcome)) return 1;
  }
  return 0;
}

std::string run(Engine engine, const Damage& damage) {
  std::fflush(stdout);
  const pid_t child = ::fork();
  if (child == 0) {
    // Silence ODE's and MuJoCo's own messages: the verdict is the exit status.
    std::freopen("/dev/null", "w", stderr);
    int status = 1;
    try {
      status = trial_in_child(engine, damage);
    } catch (...) {
      status = 2;
    }
    std::_Exit(status);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  if (WIFSIGNALED(status)) return fmt::format("crashed (signal {})", WTERMSIG(status));
  const int code = WEXITSTATUS(status);
  return code == 0 ? "ok" : code == 1 ? "diverged" : "threw";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> factors = {1e-9, 1e-5, 1e-4,  1e-3, 0.005, 0.01, 0.02,
                                 0.03, 0.05, 0.075, 0.1,  0.15,  0.2};
  std::vector<int> legs = {0, 3};
  int first = 1;
  if (argc > 1 && std::string(argv[1]) == "--all-legs") {
    legs = {0, 1, 2, 3, 4, 5};
    first = 2;
  }
  if (argc > first) {
    factors.clear();
    for (int i = first; i < argc; ++i) factors.push_back(std::atof(argv[i]));
  }
  const char* segments[] = {"coxa", "femur", "tibia"};
  for (double f : factors)
    for (int leg : legs)
      for (int s = 0; s < kSegmentsPerLeg; ++s) {
        Damage damage;
        damage.legs[leg].segment_scale[s] = f;
        fmt::print("shorten:{}.{}:{:<8g} ODE {:<20} MuJoCo {}\n", leg, segments[s], f,
                   run(ode, damage), run(mujoco, damage));
      }
}
