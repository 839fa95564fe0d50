file(GLOB IO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
motionopt_test(motionopt_io_tests SOURCES ${IO_TEST_SOURCES}
  LIBS motionopt_io nlohmann_json::nlohmann_json)
