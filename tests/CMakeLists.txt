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

# Every test is labelled with the room it tests, so `ctest -L ROOM` runs that room's tests
# (docs/testing.md); the slow ones are labelled `slow` too. A test file's suites take its room.
set(tres_test_rooms
  adapt_algorithms_test=harness adapt_test=harness run_format_test=harness
  baselines_test=baselines campaign_test=experiments
  controller_test=hexapod damage_test=hexapod identification_test=hexapod
  self_model_test=hexapod simulated_robot_test=hexapod
  fuzz_test=hostile hostile_files_test=hostile hostile_input_test=hostile
  ite_test=ite journal_test=adaptation legged_test=legged
  mjcf_robot_description_test=mjcf_robot mjcf_robot_test=mjcf_robot
  optimizer_evaluation_cache_test=optimizer optimizer_nsga2_test=optimizer
  optimizer_zdt_test=optimizer
  protocol_test=protocol robot_server_test=protocol
  regression_classifier_test=regression regression_gp_test=regression
  regression_svr_test=regression
  render_test=render report_test=report report_trials_test=report
  resilience_acquisition_test=resilience resilience_damage_inference_test=resilience
  resilience_test=resilience resilience_variants_test=resilience
  platform_help_test=cli self_modeling_test=self_modeling stats_test=stats)
# The GoogleTest tests of 20 s or more in a full run on a shared 2-core VM, labelled `slow`
# besides their room (the scripts' are labelled where they are added). A name here that no
# test has fails the test Tests.EveryTestHasARoomAndTheSlowOnesAreLabelled.
set(tres_slow_tests
  AdaptAlgorithmsTest.EveryAlgorithmWritesACompleteRun
  AdaptAlgorithmsTest.SelfModelingRunsItsActionsThenOneGaitTrialAndResumes
  CampaignTest.TinyCampaignOfEveryAlgorithmButSelfModelingGivesACompleteReport
  SelfModel.AnswerDoesNotDependOnTheTimeStep
  SelfModeling.IdentifiesARemovedLegInAShortRun)

set(rooms)
foreach(source ${test_sources})
  get_filename_component(file ${source} NAME_WE)
  set(entry ${tres_test_rooms})
  list(FILTER entry INCLUDE REGEX "^${file}=")
  if(NOT entry)
    message(FATAL_ERROR "tests/${file}.cpp has no room: add ${file}=ROOM to tres_test_rooms")
  endif()
  string(REGEX REPLACE "^.*=" "" room "${entry}")
  list(APPEND rooms ${room})
  # Its suites: TEST(Suite, ...), TEST_F(Suite, ...); TEST_P's are instantiated as Prefix/Suite.
  file(STRINGS ${source} declarations REGEX "^TEST(_F|_P)?\\([A-Za-z0-9_]+,")
  foreach(declaration ${declarations})
    string(REGEX MATCH "^TEST(_F|_P)?\\(([A-Za-z0-9_]+)," matched "${declaration}")
    set(suite ${CMAKE_MATCH_2})
    set(pattern "${suite}.*")
    if(CMAKE_MATCH_1 STREQUAL "_P")
      set(pattern "*/${suite}.*")
    endif()
    if(DEFINED suite_room_${suite} AND NOT suite_room_${suite} STREQUAL room)
      message(FATAL_ERROR "suite ${suite} is in two rooms: ${suite_room_${suite}}, ${room}")
    endif()
    set(suite_room_${suite} ${room})
    list(APPEND room_suites_${room} ${pattern})
  endforeach()
endforeach()
list(REMOVE_DUPLICATES rooms)
foreach(room ${rooms})
  list(REMOVE_DUPLICATES room_suites_${room})
  string(JOIN ":" suites ${room_suites_${room}})
  gtest_discover_tests(tres_tests TEST_FILTER "${suites}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 LABELS ${room})
endforeach()
# gtest_discover_tests passes one label only: the slow ones get both labels from a file CTest
# reads after the discovered tests.
set(slow_labels "")
foreach(test ${tres_slow_tests})
  string(REGEX MATCH "^([^/]+/)?([A-Za-z0-9_]+)\\." matched "${test}")
  set(suite ${CMAKE_MATCH_2})
  if(NOT DEFINED suite_room_${suite})
    message(FATAL_ERROR "the slow test ${test} is in no test file's suites")
  endif()
  string(APPEND slow_labels
         "set_tests_properties([==[${test}]==] PROPERTIES LABELS \"${suite_room_${suite}};slow\")\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake "${slow_labels}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake)

# build/tres_fuzz: 10^5 protocol inputs and 10^4 of the others, with counts (fuzz_main.cpp).
add_executable(tres_fuzz fuzz_main.cpp)
target_link_libraries(tres_fuzz PRIVATE tres_fuzzing)

# The campaign over 2 MPI ranks, through the program as a user starts it.
add_test(NAME Campaign.SameResultsOverTwoMpiRanks
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_campaign_test.sh $<TARGET_FILE:tres>)
set_tests_properties(Campaign.SameResultsOverTwoMpiRanks PROPERTIES TIMEOUT 600
  LABELS "experiments;slow")

# Commands whose work is the command line's own (options, output files, refusals).
add_test(NAME CommandLine.OptionsFilesAndRefusals
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.sh $<TARGET_FILE:tres>)
set_tests_properties(CommandLine.OptionsFilesAndRefusals PROPERTIES TIMEOUT 300
  LABELS cli)

# Hostile files and sizes through the program: exit status 2, the message, the run untouched.
add_test(NAME CommandLine.HostileFilesAndSizes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_files_test.sh $<TARGET_FILE:tres>)
set_tests_properties(CommandLine.HostileFilesAndSizes PROPERTIES TIMEOUT 300
  LABELS "hostile;slow")

# The rooms of src/ depend only downwards (docs/development.md, "Where things are").
add_test(NAME Layering.EveryIncludePointsDown
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${PROJECT_SOURCE_DIR}/src)
set_tests_properties(Layering.EveryIncludePointsDown PROPERTIES LABELS structure)

# The Python module with pytest: platforms, runs, robots written in Python, resume, Ctrl-C.
add_test(NAME Python.Module
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(Python.Module PROPERTIES TIMEOUT 600 LABELS "python;slow"
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TRES_PROGRAM=$<TARGET_FILE:tres>")

# cmake --install into a fresh prefix, then the program, the module and examples/cpp from it.
add_test(NAME Install.ProgramModuleAndCppExample
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${Python_EXECUTABLE})
set_tests_properties(Install.ProgramModuleAndCppExample PROPERTIES TIMEOUT 600 LABELS install)

# The documentation: every relative link resolves, every page is reached from the README, and
# the README shows CI's test command.
add_test(NAME Docs.EveryLocalLinkExists
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py links ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.EveryPageIsReachedFromTheReadme
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py reachable ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.ReadmeShowsTheCiTestCommand
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ci-command ${PROJECT_SOURCE_DIR})
# The option tables of docs/ are what `tres help-markdown` prints (scripts/update-option-tables.py).
add_test(NAME Docs.OptionTablesAreTheProgramsOwn
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/update-option-tables.py --check
                 --tres $<TARGET_FILE:tres>)
set_tests_properties(Docs.EveryLocalLinkExists Docs.EveryPageIsReachedFromTheReadme
  Docs.ReadmeShowsTheCiTestCommand
  Docs.OptionTablesAreTheProgramsOwn PROPERTIES LABELS structure)

# Every test has a room's label, and the slow ones listed above are labelled slow.
add_test(NAME Tests.EveryTestHasARoomAndTheSlowOnesAreLabelled
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/labels_test.py ${CMAKE_CTEST_COMMAND}
                 ${PROJECT_BINARY_DIR} ${tres_slow_tests})
set_tests_properties(Tests.EveryTestHasARoomAndTheSlowOnesAreLabelled PROPERTIES LABELS structure)
