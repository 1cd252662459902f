# The experiment harness: a run of one algorithm on one platform's robot, its run directory,
# its robots (built in or remote) and ground truth.
# Each algorithm of tres adapt is one file of algorithms/ (registered in adapt_algorithms.cpp).
file(GLOB TRES_ALGORITHM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/algorithms/*.cpp)
add_library(tres_harness STATIC
  adapt.cpp
  adapt_algorithms.cpp
  ${TRES_ALGORITHM_FILES}
  ground_truth.cpp
  ite_map_file.cpp
  platform_tools.cpp
  progress.cpp
  robots.cpp
  run_config.cpp
  run_directory.cpp
  run_format.cpp
)
target_include_directories(tres_harness PUBLIC ${PROJECT_SOURCE_DIR}/src
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tres_harness PUBLIC tres_platforms tres_platform tres_resilience
  tres_ite tres_baselines tres_self_modeling tres_adaptation tres_protocol tres_regression tres_stats tres_core
  fmt::fmt nlohmann_json::nlohmann_json TBB::tbb)
# The committed predefined controllers of case G are the default of --algorithm predefined.
set(TRES_PREDEFINED_FILE ${PROJECT_SOURCE_DIR}/data/predefined-G.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TRES_PREDEFINED_FILE})
file(READ ${TRES_PREDEFINED_FILE} TRES_PREDEFINED_TEXT)
configure_file(predefined_controllers.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/harness/predefined_controllers.hpp @ONLY)
# config.json and result.json record the version that wrote them.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/harness/version.hpp @ONLY)
