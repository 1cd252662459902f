add_library(tres_optimizer STATIC
  diversity.cpp
  hypervolume.cpp
  pareto.cpp
  variation.cpp
  zdt.cpp
)
target_include_directories(tres_optimizer PUBLIC ${TRES_INCLUDE_DIRS})
target_link_libraries(tres_optimizer PUBLIC tres_core TBB::tbb)
