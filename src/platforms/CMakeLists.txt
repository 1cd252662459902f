# The platforms the program knows: built in by name, shipped descriptions, description files.
configure_file(robots_directory.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/robots_directory.hpp @ONLY)
add_library(tres_platforms STATIC platforms.cpp)
target_include_directories(tres_platforms PUBLIC ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tres_platforms PUBLIC tres_platform PRIVATE tres_hexapod_platform
  tres_mjcf_robot fmt::fmt)
