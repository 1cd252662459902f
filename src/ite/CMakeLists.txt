add_library(tres_ite STATIC behaviour_map.cpp mboa.cpp)
target_include_directories(tres_ite PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_ite PUBLIC tres_core tres_optimizer tres_regression tres_adaptation fmt::fmt)
