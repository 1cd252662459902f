# The platform interface: what the program needs of a kind of robot (header only).
add_library(tres_platform INTERFACE)
target_include_directories(tres_platform INTERFACE ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_platform INTERFACE tres_adaptation tres_self_modeling
  nlohmann_json::nlohmann_json)
