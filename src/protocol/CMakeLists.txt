add_library(tres_protocol STATIC connection.cpp messages.cpp remote_robot.cpp server.cpp)
target_include_directories(tres_protocol PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_protocol PUBLIC tres_adaptation tres_core nlohmann_json::nlohmann_json
  fmt::fmt)
