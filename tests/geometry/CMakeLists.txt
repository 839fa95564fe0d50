file(GLOB GEOMETRY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
motionopt_test(motionopt_geometry_tests SOURCES ${GEOMETRY_TEST_SOURCES}
  LIBS motionopt_geometry nlohmann_json::nlohmann_json)
