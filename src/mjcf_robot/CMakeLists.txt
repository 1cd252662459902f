# A legged robot described by a file (JSON next to an MJCF model) as a platform.
add_library(tres_mjcf_robot STATIC
  damage.cpp
  description.cpp
  file_platform.cpp
  layout.cpp
  machine.cpp
  model_file.cpp
  physics.cpp
  render.cpp
  tracking.cpp
)
target_include_directories(tres_mjcf_robot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_mjcf_robot
  PUBLIC tres_platform tres_legged tres_adaptation tres_core fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE tres_render mujoco::mujoco)
