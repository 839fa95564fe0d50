# Tests of the experiment programs: unit tests of their shared code, and end-to-end runs of
# each program's --quick mode with assertions on what it writes. A program's test is only
# compiled when the program itself is (its libraries have landed).
set_property(GLOBAL PROPERTY MOTIONOPT_PROGRAM_TESTS_ADDED TRUE)
if(NOT TARGET motionopt_experiment_output)
  return()
endif()

set(PROGRAM_TEST_SOURCES ${CMAKE_CURRENT_LIST_DIR}/experiment_output_test.cpp)
set(PROGRAM_TEST_DEFINITIONS)
get_property(programs GLOBAL PROPERTY MOTIONOPT_EXPERIMENT_PROGRAMS)
foreach(program ${programs})
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/${program}_test.cpp)
    list(APPEND PROGRAM_TEST_SOURCES ${CMAKE_CURRENT_LIST_DIR}/${program}_test.cpp)
    string(TOUPPER ${program} upper)
    list(APPEND PROGRAM_TEST_DEFINITIONS ${upper}_EXE="$<TARGET_FILE:${program}>")
  endif()
endforeach()

motionopt_test(motionopt_experiment_programs_tests SOURCES ${PROGRAM_TEST_SOURCES}
  LIBS motionopt_experiment_output nlohmann_json::nlohmann_json)
target_compile_definitions(motionopt_experiment_programs_tests PRIVATE
  ${PROGRAM_TEST_DEFINITIONS}
  MOTIONOPT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/experiments/scripts")
if(programs)
  add_dependencies(motionopt_experiment_programs_tests ${programs})
endif()
