add_library(tres_core INTERFACE)
target_include_directories(tres_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_core INTERFACE TBB::tbb fmt::fmt)
