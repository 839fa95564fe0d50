# The `motionopt` command line: one file per subcommand over motionopt_app.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(motionopt ${CLI_SOURCES})
target_link_libraries(motionopt PRIVATE motionopt_app CLI11::CLI11 motionopt_warnings)
target_compile_definitions(motionopt PRIVATE MOTIONOPT_VERSION="${PROJECT_VERSION}")
