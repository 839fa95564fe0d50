# The viewer bundle: experiments/viewer/src + three.js bundled by esbuild into one file that
# `motionopt view` inlines into its HTML page. Built only when node and the npm packages
# (experiments/viewer/build.sh runs npm ci) are there; the C++ build never needs them.
find_program(MOTIONOPT_NODE node)
set(VIEWER_ESBUILD ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
set(VIEWER_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js)  # io/export looks here
if(MOTIONOPT_NODE AND EXISTS ${VIEWER_ESBUILD})
  file(GLOB VIEWER_JS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
  add_custom_command(OUTPUT ${VIEWER_BUNDLE}
    COMMAND ${VIEWER_ESBUILD} src/main.js --bundle --minify --format=iife --target=es2020
            --log-level=warning --outfile=${VIEWER_BUNDLE}
    DEPENDS ${VIEWER_JS_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Bundling the viewer (three.js) into viewer.bundle.js"
    VERBATIM)
  add_custom_target(motionopt_viewer_bundle ALL DEPENDS ${VIEWER_BUNDLE})
else()
  message(STATUS "motionopt: viewer bundle not built (needs node and "
                 "experiments/viewer/node_modules: run bash experiments/viewer/build.sh)")
endif()

# The export and view subcommands (experiments/cli/{export,view}_command.cpp) need the
# exporters; link them into the command line here so cli's CMakeLists stays as it is.
if(TARGET motionopt AND TARGET motionopt_export)
  target_link_libraries(motionopt PRIVATE motionopt_export)
endif()
# `cmake --build build --target motionopt` (the quick start) then brings the bundle along.
if(TARGET motionopt AND TARGET motionopt_viewer_bundle)
  add_dependencies(motionopt motionopt_viewer_bundle)
endif()
