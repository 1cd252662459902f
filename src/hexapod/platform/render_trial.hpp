#pragma once
// Drawing trials for people to watch (src/hexapod/render does the drawing). The robot's trials are
// replayed from the ground-truth poses of the simulated robot: harness business, used after
// an algorithm has finished or by `tres render`, never by an algorithm.
#include <cstdint>
#include <filesystem>
#include <string>

#include "hexapod/controller.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/ode_robot.hpp"
#include "hexapod/render/trial_video.hpp"

namespace tres::hexapod {

enum class Engine { self_model, robot };

// One trial of `controller` with its poses recorded at settings.fps: on the self-model
// (undamaged MuJoCo) or on the simulated robot (ODE, damaged). Throws std::runtime_error
// when the physics diverged (nothing to show).
render::TrialPanel record_trial(Engine engine, const hexapod::Controller& controller,
                                const hexapod::Damage& damage,
                                const render::VideoSettings& settings,
                                const hexapod::OdeSettings& physics = {});

// `tres adapt --render`: the chosen controller next to the reference gait on the same damaged
// robot, as run_dir/render.mp4 (side by side) and run_dir/render.png (a strip: chosen gait
// above, reference gait below). Returns the files written.
std::vector<std::filesystem::path> render_comparison(const std::filesystem::path& run_dir,
                                                     const hexapod::Damage& damage,
                                                     const hexapod::OdeSettings& physics,
                                                     const hexapod::Controller& chosen,
                                                     const render::VideoSettings& settings = {});

}  // namespace tres::hexapod
