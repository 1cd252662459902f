# Drawing trials: MuJoCo's renderer on an offscreen EGL context, ffmpeg for the files. It sits
# above src/hexapod and is used by the program only, never by an algorithm.
add_library(tres_render STATIC
  ffmpeg.cpp
  offscreen_context.cpp
  replay.cpp
  trial_video.cpp
)
target_include_directories(tres_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_render
  PUBLIC tres_hexapod tres_core fmt::fmt
  PRIVATE mujoco::mujoco OpenGL::EGL)
