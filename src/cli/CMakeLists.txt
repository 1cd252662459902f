add_library(tres_app STATIC
  adapt.cpp
  adapt_algorithms.cpp
  appendix_e.cpp
  adapt_command.cpp
  campaign.cpp
  campaign_command.cpp
  cluster.cpp
  controller_source.cpp
  eval_command.cpp
  hexapod_bindings.cpp
  model_command.cpp
  robot_server_command.cpp
  robots.cpp
  render_command.cpp
  render_trial.cpp
  report_command.cpp
  report/analysis.cpp
  report/campaign.cpp
  report/figures.cpp
  report/markdown.cpp
  report/paper_values.cpp
  report/report.cpp
  report/tables.cpp
  predefined.cpp
  predefined_command.cpp
  experiment_command.cpp
  progress.cpp
  run_directory.cpp
  validate_command.cpp
  rollout_json.cpp
  self_modeling_bindings.cpp
  self_modeling_command.cpp
  summarize_command.cpp
)
target_include_directories(tres_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_app PUBLIC tres_resilience tres_baselines tres_self_modeling tres_adaptation
  tres_protocol tres_hexapod tres_render tres_stats CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json TBB::tbb MPI::MPI_CXX)
# tres report writes scripts/figures.py into every report: embed it at build time, and
# reconfigure when it changes.
set(TRES_FIGURES_SCRIPT ${PROJECT_SOURCE_DIR}/scripts/figures.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TRES_FIGURES_SCRIPT})
file(READ ${TRES_FIGURES_SCRIPT} TRES_FIGURES_SCRIPT_TEXT)
configure_file(report/figures_script.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/app/report/figures_script.hpp @ONLY)
# The committed predefined controllers of case G are the default of --algorithm predefined.
set(TRES_PREDEFINED_FILE ${PROJECT_SOURCE_DIR}/data/predefined-G.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TRES_PREDEFINED_FILE})
file(READ ${TRES_PREDEFINED_FILE} TRES_PREDEFINED_TEXT)
configure_file(predefined_controllers.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/app/predefined_controllers.hpp @ONLY)
target_include_directories(tres_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# config.json and result.json record the version that wrote them.
target_compile_definitions(tres_app PRIVATE TRES_VERSION="${PROJECT_VERSION}")

add_executable(tres main.cpp)
target_link_libraries(tres PRIVATE tres_app)
# The program sits at the top of the build tree: build/tres.
set_target_properties(tres PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
