add_library(tres_core INTERFACE)
target_include_directories(tres_core INTERFACE ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_core INTERFACE TBB::tbb fmt::fmt)
