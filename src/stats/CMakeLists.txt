add_library(tres_stats STATIC bootstrap.cpp descriptive.cpp rank_tests.cpp)
target_include_directories(tres_stats PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_stats PUBLIC tres_core)
