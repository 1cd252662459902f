# The hexapod's own commands (tres eval, render, validate, self-modeling, identify), registered by
# the command line beside its generic ones.
add_library(tres_hexapod_tools STATIC
  eval_command.cpp
  identify_command.cpp
  render_command.cpp
  self_modeling_command.cpp
  validate_command.cpp
)
target_include_directories(tres_hexapod_tools PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_hexapod_tools PUBLIC tres_hexapod_platform tres_hexapod tres_hexapod_render tres_render
  tres_harness tres_stats tres_core CLI11::CLI11 fmt::fmt TBB::tbb)
