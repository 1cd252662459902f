add_library(tres_resilience STATIC acquisition.cpp damage_inference.cpp t_resilience.cpp variants.cpp)
target_include_directories(tres_resilience PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_resilience PUBLIC tres_adaptation tres_optimizer tres_regression TBB::tbb)
