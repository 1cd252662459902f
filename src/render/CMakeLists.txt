# Drawing for people to watch, knowing no robot: MuJoCo's renderer on an offscreen EGL
# context (the scene, a following camera, the panel overlay, the pixels read back) and ffmpeg
# for the files. Each platform draws its own robot with it (src/hexapod/render,
# src/mjcf_robot/render.cpp); used by the program only, never by an algorithm.
add_library(tres_render STATIC
  ffmpeg.cpp
  mujoco_view.cpp
  offscreen_context.cpp
)
target_include_directories(tres_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_render
  PUBLIC tres_core fmt::fmt mujoco::mujoco
  PRIVATE OpenGL::EGL)
