file(GLOB SCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER SCENE_TEST_SOURCES EXCLUDE REGEX "mujoco_scene_reference_test\\.cpp$")
motionopt_test(motionopt_geometry_scene_tests SOURCES ${SCENE_TEST_SOURCES}
  LIBS motionopt_geometry_scene)

# MuJoCo (Debian's libmujoco-dev 2.2) as the reference for scenes: static geom poses and
# hfield heights. Its headers stay in this one test file; without the library the program
# still builds and its tests say why they skip.
find_path(MOTIONOPT_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MOTIONOPT_MUJOCO_LIBRARY mujoco)
motionopt_test(motionopt_mujoco_scene_reference_tests SOURCES mujoco_scene_reference_test.cpp
  LIBS motionopt_geometry_scene)
if(MOTIONOPT_MUJOCO_INCLUDE_DIR AND MOTIONOPT_MUJOCO_LIBRARY)
  target_include_directories(motionopt_mujoco_scene_reference_tests PRIVATE ${MOTIONOPT_MUJOCO_INCLUDE_DIR})
  target_link_libraries(motionopt_mujoco_scene_reference_tests PRIVATE ${MOTIONOPT_MUJOCO_LIBRARY})
  target_compile_definitions(motionopt_mujoco_scene_reference_tests PRIVATE MOTIONOPT_HAVE_MUJOCO=1)
endif()
