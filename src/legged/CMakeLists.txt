# What every legged platform has, whatever its engine: the odometry's reading of a trial, the
# settle-then-drive trial schedule and servo law, the rule of controller parameters. Used by
# the built-in hexapod (src/hexapod) and the described robots (src/mjcf_robot); it knows no
# algorithm and no one platform.
add_library(tres_legged STATIC controller_parameters.cpp odometry.cpp)
target_include_directories(tres_legged PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_legged PUBLIC tres_core fmt::fmt nlohmann_json::nlohmann_json)
