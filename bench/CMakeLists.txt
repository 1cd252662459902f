file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(tres_bench ${bench_sources})
target_link_libraries(tres_bench PRIVATE ${TRES_LIBRARIES} benchmark::benchmark_main)

# How short a segment the simulators survive (the bound of `shorten`, hexapod/damage.hpp).
add_executable(tres_shorten_bound shorten_bound.cpp)
target_link_libraries(tres_shorten_bound PRIVATE ${TRES_LIBRARIES})
