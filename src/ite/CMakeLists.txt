add_library(tres_ite STATIC behaviour_map.cpp mboa.cpp)
target_include_directories(tres_ite PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_ite PUBLIC tres_core tres_optimizer tres_regression tres_adaptation fmt::fmt)
