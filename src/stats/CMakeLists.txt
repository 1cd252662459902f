add_library(tres_stats STATIC descriptive.cpp rank_tests.cpp)
target_include_directories(tres_stats PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_stats PUBLIC tres_core)
