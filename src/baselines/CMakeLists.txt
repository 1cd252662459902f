add_library(tres_baselines STATIC trials.cpp local_search.cpp policy_gradient.cpp)
target_include_directories(tres_baselines PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_baselines PUBLIC tres_adaptation tres_core fmt::fmt)
