# The experiments on top of the harness: the campaign (over MPI ranks), appendix E, the
# learning of predefined controllers.
add_library(tres_experiments STATIC
  appendix_e.cpp
  campaign.cpp
  cluster.cpp
  ite_map.cpp
  predefined.cpp
)
target_include_directories(tres_experiments PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tres_experiments PUBLIC tres_harness tres_ite tres_baselines tres_stats tres_core
  fmt::fmt nlohmann_json::nlohmann_json TBB::tbb MPI::MPI_CXX)
