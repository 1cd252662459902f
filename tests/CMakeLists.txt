include(GoogleTest)
# The fuzzers, shared by the test suite (few inputs) and tres_fuzz (many).
add_library(tres_fuzzing STATIC fuzz.cpp)
target_link_libraries(tres_fuzzing PUBLIC ${TRES_LIBRARIES})
target_compile_definitions(tres_fuzzing PRIVATE TRES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test binary: every *_test.cpp in this folder.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(tres_tests ${test_sources})
target_link_libraries(tres_tests PRIVATE ${TRES_LIBRARIES} tres_fuzzing GTest::gtest_main TBB::tbb)
# Where the shipped robot descriptions are (tests/mjcf_robot_test.cpp).
target_compile_definitions(tres_tests PRIVATE TRES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tres_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# build/tres_fuzz: 10^5 protocol inputs and 10^4 of the others, with counts (fuzz_main.cpp).
add_executable(tres_fuzz fuzz_main.cpp)
target_link_libraries(tres_fuzz PRIVATE tres_fuzzing)

# The campaign over 2 MPI ranks, through the program as a user starts it.
add_test(NAME Campaign.SameResultsOverTwoMpiRanks
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_campaign_test.sh $<TARGET_FILE:tres>)
set_tests_properties(Campaign.SameResultsOverTwoMpiRanks PROPERTIES TIMEOUT 600)

# Commands whose work is the command line's own (options, output files, refusals).
add_test(NAME CommandLine.OptionsFilesAndRefusals
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.sh $<TARGET_FILE:tres>)
set_tests_properties(CommandLine.OptionsFilesAndRefusals PROPERTIES TIMEOUT 300)

# Hostile files and sizes through the program: exit status 2, the message, the run untouched.
add_test(NAME CommandLine.HostileFilesAndSizes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_files_test.sh $<TARGET_FILE:tres>)
set_tests_properties(CommandLine.HostileFilesAndSizes PROPERTIES TIMEOUT 300)

# The rooms of src/ depend only downwards (docs/development.md, "Where things are").
add_test(NAME Layering.EveryIncludePointsDown
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${PROJECT_SOURCE_DIR}/src)

# The Python module with pytest: platforms, runs, robots written in Python, resume, Ctrl-C.
add_test(NAME Python.Module
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(Python.Module PROPERTIES TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TRES_PROGRAM=$<TARGET_FILE:tres>")

# cmake --install into a fresh prefix, then the program, the module and examples/cpp from it.
add_test(NAME Install.ProgramModuleAndCppExample
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${Python_EXECUTABLE})
set_tests_properties(Install.ProgramModuleAndCppExample PROPERTIES TIMEOUT 600)

# The documentation: every relative link resolves, and the README shows CI's test command.
add_test(NAME Docs.EveryLocalLinkExists
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py links ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.ReadmeShowsTheCiTestCommand
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ci-command ${PROJECT_SOURCE_DIR})
# The option tables of docs/ are what `tres help-markdown` prints (scripts/update-option-tables.py).
add_test(NAME Docs.OptionTablesAreTheProgramsOwn
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/update-option-tables.py --check
                 --tres $<TARGET_FILE:tres>)
