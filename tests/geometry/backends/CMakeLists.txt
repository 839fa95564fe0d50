# One test program per SDF backend (each links only its own heavy library), plus the
# factory and the cross-backend accuracy comparison.
set(BACKEND_TEST_DIR ${CMAKE_CURRENT_SOURCE_DIR})
motionopt_test(motionopt_geometry_embree_tests
  SOURCES ${BACKEND_TEST_DIR}/embree_mesh_query_test.cpp
          ${BACKEND_TEST_DIR}/embree_signed_distance_test.cpp
          ${BACKEND_TEST_DIR}/surface_projection_test.cpp
  LIBS motionopt_geometry_embree motionopt_geometry)
motionopt_test(motionopt_geometry_cgal_tests
  SOURCES ${BACKEND_TEST_DIR}/cgal_signed_distance_test.cpp
  LIBS motionopt_geometry_cgal)
motionopt_test(motionopt_geometry_vdb_tests
  SOURCES ${BACKEND_TEST_DIR}/vdb_signed_distance_test.cpp
  LIBS motionopt_geometry_vdb motionopt_geometry_embree)
if(TARGET motionopt_sdf)
  motionopt_test(motionopt_sdf_tests SOURCES ${BACKEND_TEST_DIR}/sdf_factory_test.cpp
    ${BACKEND_TEST_DIR}/open_mesh_distance_bound_test.cpp
    LIBS motionopt_sdf motionopt_geometry_vdb motionopt_geometry_embree motionopt_geometry_cgal)
  # The factory alone: "vdb" through its module (links no OpenVDB of its own).
  motionopt_test(motionopt_vdb_module_tests SOURCES ${BACKEND_TEST_DIR}/vdb_module_test.cpp
    LIBS motionopt_sdf)
  # Reads PARC's terrains through io.
  motionopt_test(motionopt_sdf_accuracy_tests
    SOURCES ${BACKEND_TEST_DIR}/sdf_backend_accuracy_test.cpp
            ${BACKEND_TEST_DIR}/overlapping_solids_test.cpp
            ${BACKEND_TEST_DIR}/sloppy_meshes_test.cpp
    LIBS motionopt_sdf motionopt_geometry_vdb motionopt_geometry_embree motionopt_geometry_cgal
         motionopt_io)
endif()
if(TARGET motionopt_sdf AND TARGET motionopt_geometry_scene)
  # The generated MJCF level on every backend.
  motionopt_test(motionopt_scene_level_tests SOURCES ${BACKEND_TEST_DIR}/scene_level_test.cpp
    LIBS motionopt_sdf motionopt_geometry_scene motionopt_geometry_vdb)
endif()
