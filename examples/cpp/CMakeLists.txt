# A program of your own on the installed tres: T-Resilience adapting a toy robot.
#   cmake -S examples/cpp -B toy -DCMAKE_PREFIX_PATH=P && cmake --build toy && toy/toy_robot
# (P: where tres is installed; not needed for /usr).
cmake_minimum_required(VERSION 3.25)
project(toy_robot LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(tres 0.1 REQUIRED)
add_executable(toy_robot toy_robot.cpp)
target_link_libraries(toy_robot PRIVATE tres::resilience)
