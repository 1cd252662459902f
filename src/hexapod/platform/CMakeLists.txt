# The hexapod as a platform: src/hexapod and its drawing behind the platform interface.
add_library(tres_hexapod_platform STATIC
  bindings.cpp
  hexapod_platform.cpp
  published_results.cpp
  render_trial.cpp
  rollout_json.cpp
  self_modeling.cpp
)
target_include_directories(tres_hexapod_platform PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_hexapod_platform PUBLIC tres_platform tres_hexapod tres_hexapod_render tres_render
  tres_self_modeling tres_adaptation tres_core fmt::fmt nlohmann_json::nlohmann_json)
