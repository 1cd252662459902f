#pragma once
// Queries on a compiled model that more than one of src/mjcf_robot's files make (internal).
#include <mujoco/mujoco.h>

namespace tres::mjcf_robot::detail {

// Whether `body` (a body of the model, not the world) is `root` or in its subtree.
bool in_subtree(const mjModel& m, int body, int root);

}  // namespace tres::mjcf_robot::detail
