# The Python module: build/python/tres (PYTHONPATH=build/python), installed in
# P/${TRES_PYTHON_DIR}/tres (on Debian's python3 path for P = /usr).
set(TRES_PYTHON_DIR lib/python3/dist-packages CACHE STRING
  "Where cmake --install puts the Python package tres, under the prefix")
set(TRES_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/tres)
pybind11_add_module(tres_python MODULE module.cpp)
set_target_properties(tres_python PROPERTIES OUTPUT_NAME _tres
  LIBRARY_OUTPUT_DIRECTORY ${TRES_PYTHON_PACKAGE})
target_link_libraries(tres_python PRIVATE tres_harness tres_platforms tres_platform fmt::fmt
  nlohmann_json::nlohmann_json)
configure_file(tres/__init__.py ${TRES_PYTHON_PACKAGE}/__init__.py COPYONLY)
install(TARGETS tres_python LIBRARY DESTINATION ${TRES_PYTHON_DIR}/tres)
install(FILES tres/__init__.py DESTINATION ${TRES_PYTHON_DIR}/tres)
