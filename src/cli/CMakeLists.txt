# The command line: one thin file per command over the rooms below.
add_library(tres_cli STATIC
  adapt_command.cpp
  campaign_command.cpp
  experiment_command.cpp
  ite_map_command.cpp
  help_markdown_command.cpp
  model_command.cpp
  predefined_command.cpp
  report_command.cpp
  robot_server_command.cpp
  summarize_command.cpp
)
target_include_directories(tres_cli PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_cli PUBLIC tres_experiments tres_report tres_harness tres_platforms
  tres_hexapod_platform tres_protocol tres_stats CLI11::CLI11 fmt::fmt TBB::tbb)

add_executable(tres main.cpp)
target_link_libraries(tres PRIVATE tres_cli tres_hexapod_tools)
# The program sits at the top of the build tree: build/tres.
set_target_properties(tres PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
