cmake_minimum_required(VERSION 3.25)
project(tres VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
# The libraries go into the Python module (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
# The include folder of the libraries: src/ in the build tree, include/tres once installed.
set(TRES_INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tres>)

# Every dependency is a Debian package (scripts/setup.sh installs them); none is optional.
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(TBB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the Gaussian-process regressor
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)  # offscreen rendering (src/render)
find_library(LIBSVM_LIBRARY svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
# The Python module is built for Debian's python3, whatever python is first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# The program's shipped files in the build tree where the program finds them once installed
# (src/platforms/shared_files.hpp): build/share/tres/{data,robots} link to the source tree.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/tres)
foreach(folder data robots)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${PROJECT_BINARY_DIR}/share/tres/${folder}
    SYMBOLIC)
endforeach()

# The rooms of src/, lowest first; dependencies point down only (tests/layering_test.py).
# Generic libraries: they know nothing of robots.
add_subdirectory(src/core)
add_subdirectory(src/stats)
add_subdirectory(src/optimizer)
add_subdirectory(src/regression)
add_subdirectory(src/adaptation)
add_subdirectory(src/resilience)
add_subdirectory(src/self_modeling)
add_subdirectory(src/baselines)
# Intelligent Trial and Error (Cully et al. 2015): a behaviour map, then M-BOA on the robot.
add_subdirectory(src/ite)
# The robot protocol: a remote robot and the server loop (docs/robot-protocol.md).
add_subdirectory(src/protocol)
# What the program needs of a kind of robot.
add_subdirectory(src/platform)
# Drawing, knowing no robot.
add_subdirectory(src/render)
# What every legged platform has; the hexapod, its drawing, and the hexapod as a platform:
# they know nothing of algorithms.
add_subdirectory(src/legged)
add_subdirectory(src/hexapod)
add_subdirectory(src/hexapod/render)
add_subdirectory(src/hexapod/platform)
# Any legged robot described by a file next to its MJCF model, as a platform.
add_subdirectory(src/mjcf_robot)
add_subdirectory(src/platforms)
# The program: the harness, the experiments and the report over it, the command line on top.
add_subdirectory(src/harness)
add_subdirectory(src/experiments)
add_subdirectory(src/report)
# The hexapod's own commands (eval, model, render, validate, self-modeling), over the harness.
add_subdirectory(src/hexapod/tools)
add_subdirectory(src/cli)
# The Python module `tres`, over the harness and the platforms.
add_subdirectory(src/python)

# What tests and benchmarks link against.
set(TRES_LIBRARIES tres_core tres_stats tres_optimizer tres_regression tres_adaptation
  tres_resilience tres_baselines tres_ite tres_self_modeling tres_protocol tres_legged tres_hexapod tres_render tres_hexapod_render
  tres_hexapod_platform tres_mjcf_robot tres_platforms tres_harness tres_experiments tres_report tres_hexapod_tools tres_cli)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)

# cmake --install: the program, its shipped files, the Python module, and for C++ users the
# generic libraries, the adaptation layer and the platform interface as the CMake package
# `tres` (cmake/tresConfig.cmake.in).
include(cmake/install.cmake)
