# The hexapod's drawing on the generic renderer (src/render): recorded trials replayed on the
# damaged robot's MuJoCo model with its damage coloured, the ground grid, the start line and
# the body's path.
add_library(tres_hexapod_render STATIC
  replay.cpp
  trial_video.cpp
)
target_include_directories(tres_hexapod_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_hexapod_render
  PUBLIC tres_hexapod tres_render tres_core fmt::fmt
  PRIVATE mujoco::mujoco)
