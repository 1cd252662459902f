add_library(tres_app STATIC
  adapt.cpp
  adapt_algorithms.cpp
  appendix_e.cpp
  adapt_command.cpp
  controller_source.cpp
  eval_command.cpp
  hexapod_bindings.cpp
  model_command.cpp
  predefined.cpp
  predefined_command.cpp
  experiment_command.cpp
  progress.cpp
  run_directory.cpp
  validate_command.cpp
  rollout_json.cpp
  summarize_command.cpp
)
target_include_directories(tres_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_app PUBLIC tres_resilience tres_baselines tres_adaptation tres_hexapod tres_stats
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json TBB::tbb)
# config.json and result.json record the version that wrote them.
target_compile_definitions(tres_app PRIVATE TRES_VERSION="${PROJECT_VERSION}")

add_executable(tres main.cpp)
target_link_libraries(tres PRIVATE tres_app)
# The program sits at the top of the build tree: build/tres.
set_target_properties(tres PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
