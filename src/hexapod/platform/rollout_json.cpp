#include "hexapod/platform/rollout_json.hpp"

namespace tres::hexapod {

nlohmann::json contacts_json(const hexapod::ContactMatrix& contacts) {
  nlohmann::json legs = nlohmann::json::array();
  for (const auto& leg : contacts) legs.push_back(std::vector<int>(leg.begin(), leg.end()));
  return legs;
}

nlohmann::json trajectory_json(const hexapod::Rollout& rollout) {
  nlohmann::json poses = nlohmann::json::array();
  for (const hexapod::PlanarPose& p : rollout.trajectory) poses.push_back({p.x, p.y, p.yaw});
  return poses;
}

}  // namespace tres::hexapod
