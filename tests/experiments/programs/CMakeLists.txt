# Tests of the experiment programs: unit tests of their shared code, and end-to-end runs of
# each program's --quick mode with assertions on what it writes. A program's test is only
# compiled when the program itself is (its libraries have landed).
if(NOT TARGET motionopt_experiment_output)
  return()
endif()

set(PROGRAM_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/experiment_output_test.cpp)
set(PROGRAM_TEST_DEFINITIONS)
get_property(programs GLOBAL PROPERTY MOTIONOPT_EXPERIMENT_PROGRAMS)
foreach(program ${programs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${program}_test.cpp)
    list(APPEND PROGRAM_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${program}_test.cpp)
    string(TOUPPER ${program} upper)
    list(APPEND PROGRAM_TEST_DEFINITIONS ${upper}_EXE="$<TARGET_FILE:${program}>")
  endif()
endforeach()

# Not motionopt_test: gtest_discover_tests would make every TEST its own process and rerun
# the program each time. One ctest entry per suite runs each program once.
add_executable(motionopt_experiment_programs_tests ${PROGRAM_TEST_SOURCES})
target_link_libraries(motionopt_experiment_programs_tests PRIVATE motionopt_experiment_output
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main motionopt_warnings)
target_compile_definitions(motionopt_experiment_programs_tests PRIVATE
  ${PROGRAM_TEST_DEFINITIONS}
  MOTIONOPT_SHARED_DIR="${MOTIONOPT_SHARED_DIR}"
  MOTIONOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MOTIONOPT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  MOTIONOPT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/experiments/scripts")
if(programs)
  add_dependencies(motionopt_experiment_programs_tests ${programs})
endif()

add_test(NAME experiments.output
  COMMAND motionopt_experiment_programs_tests
    --gtest_filter=ExperimentTable.*:ExperimentOutput.*:PowerFit.*:Percentile.*:ThreadLimit.*:MakeManifest.*)
set_tests_properties(experiments.output PROPERTIES LABELS "unit;experiments" TIMEOUT 120)
set(suite_compare_sdf_backends CompareSdfBackends)
set(suite_nonheightfield_terrain NonheightfieldTerrain)
set(suite_parc_parity ParcParity)
set(suite_scaling Scaling)
set(suite_footskate Footskate)
foreach(program ${programs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${program}_test.cpp AND DEFINED suite_${program})
    add_test(NAME experiments.${program}
      COMMAND motionopt_experiment_programs_tests --gtest_filter=${suite_${program}}.*)
    set_tests_properties(experiments.${program} PROPERTIES LABELS "unit;experiments" TIMEOUT 600)
  endif()
endforeach()
