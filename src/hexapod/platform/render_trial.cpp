#include "hexapod/platform/render_trial.hpp"

#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/platform/bindings.hpp"

namespace tres::hexapod {

render::TrialPanel record_trial(Engine engine, const Controller& controller, const Damage& damage,
                                const render::VideoSettings& settings, const OdeSettings& physics) {
  render::check_video_settings(settings);
  const TrialSchedule schedule = render::recording_schedule(settings);
  const RolloutOutcome outcome =
      engine == Engine::robot
          ? OdeHexapod(paper_hexapod(), damage, physics).simulate(controller, schedule)
          : MujocoHexapod(paper_hexapod()).simulate(controller, schedule);
  if (const auto* d = std::get_if<Divergence>(&outcome))
    throw std::runtime_error(
        fmt::format("the {} simulation diverged at t = {:.2f} s ({}): there is no trial to show",
                    engine == Engine::robot ? "robot" : "self-model", d->time, d->reason));
  const Rollout& r = std::get<Rollout>(outcome);
  return {.title = "", .poses = r.poses, .start_x = r.start.x};
}

std::vector<std::filesystem::path> render_comparison(const std::filesystem::path& run_dir,
                                                     const Damage& damage,
                                                     const OdeSettings& physics,
                                                     const Controller& chosen,
                                                     const render::VideoSettings& settings) {
  std::vector<render::TrialPanel> panels = {
      record_trial(Engine::robot, chosen, damage, settings, physics),
      record_trial(Engine::robot, reference_gait(), damage, settings, physics)};
  panels[0].title = "chosen gait";
  panels[1].title = "reference gait";
  const MujocoHexapod scene(paper_hexapod(), damage);
  const std::string caption = fmt::format("robot, damage {}", to_string(damage));
  std::vector<std::filesystem::path> written = {run_dir / "render.mp4", run_dir / "render.png"};
  for (const auto& file : written) render::render_trials(scene, panels, settings, caption, file);
  return written;
}

}  // namespace tres::hexapod
