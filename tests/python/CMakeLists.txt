# The Python package's tests (pytest), one ctest test per file so that ctest -j runs them side
# by side. Each finds the package through PYTHONPATH (the build's python/ folder, README's
# line) and the shared data through MOTIONOPT_SHARED_DIR.
if(NOT TARGET motionopt_python)
  return()
endif()

file(GLOB PYTHON_TEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${PYTHON_TEST_FILES})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${MOTIONOPT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --rootdir ${CMAKE_CURRENT_SOURCE_DIR} ${file})
  set_tests_properties(python.${name} PROPERTIES
    LABELS python
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${MOTIONOPT_PYTHON_DIR};MOTIONOPT_SHARED_DIR=${MOTIONOPT_SHARED_DIR};MOTIONOPT_CLI=$<TARGET_FILE:motionopt>;MOTIONOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
