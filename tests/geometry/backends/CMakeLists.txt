# One test program per SDF backend (each links only its own heavy library), plus the
# factory and the cross-backend accuracy comparison.
set(BACKEND_TEST_DIR ${CMAKE_CURRENT_SOURCE_DIR})
motionopt_test(motionopt_geometry_embree_tests
  SOURCES ${BACKEND_TEST_DIR}/embree_mesh_query_test.cpp
          ${BACKEND_TEST_DIR}/embree_signed_distance_test.cpp
          ${BACKEND_TEST_DIR}/surface_projection_test.cpp
  LIBS motionopt_geometry_embree)
motionopt_test(motionopt_geometry_cgal_tests
  SOURCES ${BACKEND_TEST_DIR}/cgal_signed_distance_test.cpp
  LIBS motionopt_geometry_cgal)
motionopt_test(motionopt_geometry_vdb_tests
  SOURCES ${BACKEND_TEST_DIR}/vdb_signed_distance_test.cpp
  LIBS motionopt_geometry_vdb motionopt_geometry_embree)
if(TARGET motionopt_sdf)
  file(GLOB SDF_TEST_SOURCES CONFIGURE_DEPENDS ${BACKEND_TEST_DIR}/sdf_*_test.cpp)
  motionopt_test(motionopt_sdf_tests SOURCES ${SDF_TEST_SOURCES} LIBS motionopt_sdf
    $<TARGET_NAME_IF_EXISTS:motionopt_io>)
endif()
