# `tres report`: the paper's tables and figures from run directories.
add_library(tres_report STATIC
  analysis.cpp
  campaign.cpp
  figures.cpp
  markdown.cpp
  paper_values.cpp
  report.cpp
  tables.cpp
)
target_include_directories(tres_report PUBLIC ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tres_report PUBLIC tres_harness tres_stats tres_core fmt::fmt
  nlohmann_json::nlohmann_json)
# tres report writes scripts/figures.py into every report: embed it at build time, and
# reconfigure when it changes.
set(TRES_FIGURES_SCRIPT ${PROJECT_SOURCE_DIR}/scripts/figures.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TRES_FIGURES_SCRIPT})
file(READ ${TRES_FIGURES_SCRIPT} TRES_FIGURES_SCRIPT_TEXT)
configure_file(figures_script.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/report/figures_script.hpp @ONLY)
