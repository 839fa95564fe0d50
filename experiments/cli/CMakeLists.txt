# The `motionopt` command line: one file per subcommand over motionopt_app (export and view
# come from the viewer's files here, over io/export).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(motionopt ${CLI_SOURCES})
target_link_libraries(motionopt PRIVATE motionopt_app CLI11::CLI11 motionopt_warnings)
if(TARGET motionopt_export)
  target_link_libraries(motionopt PRIVATE motionopt_export)
endif()
target_compile_definitions(motionopt PRIVATE MOTIONOPT_VERSION="${PROJECT_VERSION}")
