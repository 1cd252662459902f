# The platforms the program knows: built in by name, shipped descriptions, description files;
# and where the shipped files are (shared_files.hpp).
add_library(tres_platforms STATIC platforms.cpp shared_files.cpp)
target_include_directories(tres_platforms PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_platforms PUBLIC tres_platform PRIVATE tres_hexapod_platform
  tres_mjcf_robot fmt::fmt ${CMAKE_DL_LIBS})
