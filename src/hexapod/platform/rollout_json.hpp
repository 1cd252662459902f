#pragma once
#include <nlohmann/json.hpp>

#include "hexapod/rollout.hpp"

namespace tres::hexapod {

// Contacts as 6 lists of 0/1, trajectory as lists of [x, y, yaw], plus the flags.
nlohmann::json contacts_json(const hexapod::ContactMatrix& contacts);
nlohmann::json trajectory_json(const hexapod::Rollout& rollout);

}  // namespace tres::hexapod
