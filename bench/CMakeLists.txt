file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(tres_bench ${bench_sources})
target_link_libraries(tres_bench PRIVATE ${TRES_LIBRARIES} benchmark::benchmark_main)
