add_library(tres_adaptation STATIC journal.cpp)
target_include_directories(tres_adaptation PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_adaptation PUBLIC tres_core nlohmann_json::nlohmann_json fmt::fmt)
