add_library(tres_core INTERFACE)
target_include_directories(tres_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
