add_library(tres_hexapod STATIC
  body_plan.cpp
  candidate_model.cpp
  controller.cpp
  damage.cpp
  identification.cpp
  mujoco_self_model.cpp
  one_leg_action.cpp
  ode_robot.cpp
  rollout.cpp
  simulated_robot.cpp
)
target_include_directories(tres_hexapod PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_hexapod
  PUBLIC tres_legged tres_core fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE mujoco::mujoco PkgConfig::ODE)
