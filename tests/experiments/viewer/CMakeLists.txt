# Tests of io/export (glTF, BVH, viewer page) and the browser test of the viewer page.
if(NOT TARGET motionopt_export)
  message(STATUS "motionopt: viewer tests skipped (no motionopt_export: tinygltf missing?)")
  return()
endif()

find_package(TinyGLTF CONFIG REQUIRED)  # imported targets are per directory
file(GLOB VIEWER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The export/view subcommands are tested through CLI11 with their own sources (the
# `motionopt` binary is cli's).
list(FILTER VIEWER_TEST_SOURCES EXCLUDE REGEX "viewer_commands_test\\.cpp$")
motionopt_test(motionopt_viewer_tests SOURCES ${VIEWER_TEST_SOURCES}
  LIBS motionopt_export TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
if(TARGET motionopt_app)
  set(CLI_DIR ${PROJECT_SOURCE_DIR}/experiments/cli)
  motionopt_test(motionopt_viewer_commands_tests
    SOURCES viewer_commands_test.cpp ${CLI_DIR}/export_command.cpp ${CLI_DIR}/view_command.cpp
            ${CLI_DIR}/viewer_inputs.cpp
    LIBS motionopt_app motionopt_export CLI11::CLI11 TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
endif()

# The page in a real browser: headless Chromium driven by playwright-core (npm, installed by
# experiments/viewer/build.sh). Registered only when everything it needs is there.
set(VIEWER_DIR ${PROJECT_SOURCE_DIR}/experiments/viewer)
find_program(MOTIONOPT_NODE node)
find_program(MOTIONOPT_CHROMIUM NAMES chromium chromium-browser)
set(VIEWER_MISSING)
foreach(need MOTIONOPT_NODE MOTIONOPT_CHROMIUM)
  if(NOT ${need})
    list(APPEND VIEWER_MISSING ${need})
  endif()
endforeach()
if(NOT EXISTS ${VIEWER_DIR}/node_modules/playwright-core/package.json)
  list(APPEND VIEWER_MISSING "experiments/viewer/node_modules (bash experiments/viewer/build.sh)")
endif()
if(NOT TARGET motionopt_viewer_bundle)
  list(APPEND VIEWER_MISSING "the viewer bundle target")
endif()
if(VIEWER_MISSING)
  message(STATUS "motionopt: browser test of the viewer skipped; missing: ${VIEWER_MISSING}")
  return()
endif()

add_executable(motionopt_viewer_fixture viewer_fixture.cpp)
target_link_libraries(motionopt_viewer_fixture PRIVATE motionopt_export motionopt_warnings)
target_compile_definitions(motionopt_viewer_fixture PRIVATE MOTIONOPT_SHARED_DIR="${MOTIONOPT_SHARED_DIR}")
add_dependencies(motionopt_viewer_fixture motionopt_viewer_bundle)
set(VIEWER_TEST_PAGE ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser_test.html)
set(VIEWER_TEST_EXPECTED ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser_test.expected.json)
add_test(NAME viewer_page_fixture
  COMMAND motionopt_viewer_fixture ${VIEWER_TEST_PAGE} ${VIEWER_TEST_EXPECTED}
          ${CMAKE_CURRENT_BINARY_DIR}/viewer_fixture.glb)
set_tests_properties(viewer_page_fixture PROPERTIES FIXTURES_SETUP viewer_page LABELS browser
  ENVIRONMENT "MOTIONOPT_VIEWER_BUNDLE=${CMAKE_BINARY_DIR}/experiments/viewer/viewer.bundle.js")
add_test(NAME viewer_browser_test
  COMMAND ${MOTIONOPT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.mjs
          ${VIEWER_TEST_PAGE} ${VIEWER_TEST_EXPECTED} ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser_test.png)
set_tests_properties(viewer_browser_test PROPERTIES FIXTURES_REQUIRED viewer_page
  LABELS browser TIMEOUT 300
  ENVIRONMENT "MOTIONOPT_VIEWER_DIR=${VIEWER_DIR};CHROMIUM=${MOTIONOPT_CHROMIUM}")

if(EXISTS ${VIEWER_DIR}/node_modules/gltf-validator/package.json)
  add_test(NAME gltf_validator_test
    COMMAND ${MOTIONOPT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validator_test.mjs
            ${CMAKE_CURRENT_BINARY_DIR}/viewer_fixture.glb)
  set_tests_properties(gltf_validator_test PROPERTIES FIXTURES_REQUIRED viewer_page
    LABELS browser TIMEOUT 120 ENVIRONMENT "MOTIONOPT_VIEWER_DIR=${VIEWER_DIR}")
endif()
