add_library(tres_self_modeling STATIC self_modeling.cpp)
target_include_directories(tres_self_modeling PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_self_modeling PUBLIC tres_adaptation tres_optimizer TBB::tbb fmt::fmt)
