# Tests of io/export (glTF, BVH, viewer page) and the browser test of the viewer page.
if(NOT TARGET motionopt_export)
  message(STATUS "motionopt: viewer tests skipped (no motionopt_export: tinygltf missing?)")
  return()
endif()

find_package(TinyGLTF CONFIG REQUIRED)  # imported targets are per directory
file(GLOB VIEWER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Until geometry's point sampling lands the page (penetration) cannot link.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/geometry/primitive_sampling.cpp)
  list(FILTER VIEWER_TEST_SOURCES EXCLUDE REGEX "viewer_page_test\\.cpp$")
endif()
motionopt_test(motionopt_viewer_tests SOURCES ${VIEWER_TEST_SOURCES}
  LIBS motionopt_export TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
