file(GLOB GEOMETRY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
motionopt_test(motionopt_geometry_tests SOURCES ${GEOMETRY_TEST_SOURCES}
  LIBS motionopt_geometry nlohmann_json::nlohmann_json)

# The heavy backends (OpenVDB, Embree, CGAL) have a test program of their own.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/backends/CMakeLists.txt)
  add_subdirectory(backends)
endif()

# Skinned glTF characters (tinygltf), a program of their own like the heavy backends.
if(TARGET motionopt_geometry_skin)
  motionopt_test(motionopt_geometry_skin_tests SOURCES skin/skin_points_test.cpp
    LIBS motionopt_geometry_skin nlohmann_json::nlohmann_json)
endif()

# The MJCF scene reader (pugixml, libpng) and its generated level.
if(TARGET motionopt_geometry_scene)
  add_subdirectory(scene)
endif()
