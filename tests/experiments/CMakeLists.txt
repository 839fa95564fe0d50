# Tests of the command line and its library. End-to-end tests run the built `motionopt`
# binary (its path comes in as MOTIONOPT_CLI).
file(GLOB EXPERIMENTS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# viewer*_test.cpp belong to the viewer's own test program (viewer/CMakeLists.txt).
list(FILTER EXPERIMENTS_TEST_SOURCES EXCLUDE REGEX "/viewer[^/]*$")
if(EXPERIMENTS_TEST_SOURCES AND TARGET motionopt_app)
  motionopt_test(motionopt_experiments_tests SOURCES ${EXPERIMENTS_TEST_SOURCES}
    LIBS motionopt_app nlohmann_json::nlohmann_json yaml-cpp)
  if(TARGET motionopt)
    target_compile_definitions(motionopt_experiments_tests PRIVATE
      MOTIONOPT_CLI="$<TARGET_FILE:motionopt>")
    add_dependencies(motionopt_experiments_tests motionopt)
  endif()
endif()

# The viewer's and the experiment programs' own test folders.
foreach(dir viewer programs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
