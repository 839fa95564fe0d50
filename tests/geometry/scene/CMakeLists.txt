file(GLOB SCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
motionopt_test(motionopt_geometry_scene_tests SOURCES ${SCENE_TEST_SOURCES}
  LIBS motionopt_geometry_scene)

