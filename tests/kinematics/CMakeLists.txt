file(GLOB KINEMATICS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
motionopt_test(motionopt_kinematics_tests SOURCES ${KINEMATICS_TEST_SOURCES}
  LIBS motionopt_kinematics nlohmann_json::nlohmann_json)
