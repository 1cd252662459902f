# The platforms the program knows, by name.
add_library(tres_platforms STATIC platforms.cpp)
target_include_directories(tres_platforms PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_platforms PUBLIC tres_platform PRIVATE tres_hexapod_platform fmt::fmt)
