# motionopt_library(<target> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# One static library per module; include paths are relative to the project root
# (#include "kinematics/model.h").
function(motionopt_library target)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(STATUS "motionopt: ${target} has no sources yet; skipped")
    return()
  endif()
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS} motionopt_warnings)
endfunction()

# motionopt_test(<name> SOURCES ... LIBS ...): a GoogleTest program registered with ctest.
function(motionopt_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main motionopt_warnings)
  target_compile_definitions(${name} PRIVATE MOTIONOPT_SHARED_DIR="${MOTIONOPT_SHARED_DIR}"
                                             MOTIONOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MOTIONOPT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# motionopt_benchmark(<name> SOURCES ... LIBS ...): built, never run by ctest.
function(motionopt_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark motionopt_warnings)
  target_compile_definitions(${name} PRIVATE MOTIONOPT_SHARED_DIR="${MOTIONOPT_SHARED_DIR}")
endfunction()
