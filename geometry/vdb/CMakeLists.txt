# OpenVDB backend ("vdb"): narrow-band level set of a closed mesh, cached as .vdb files.
# Uses only header-only types of geometry/ (TriangleMesh, SignedDistance), so it does not
# link motionopt_geometry; the factory (motionopt_sdf) does.
motionopt_library(motionopt_geometry_vdb
  SOURCES vdb_signed_distance.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS OpenVDB::openvdb TBB::tbb)

# The module the factory opens on first use of "vdb" (geometry/vdb/vdb_backend.h says why):
# OpenVDB stays out of every other process. --no-undefined: everything it needs is linked in.
add_library(motionopt_vdb MODULE vdb_plugin.cpp)
target_include_directories(motionopt_vdb PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(motionopt_vdb PRIVATE motionopt_geometry_vdb motionopt_warnings)
target_link_options(motionopt_vdb PRIVATE -Wl,--no-undefined)
set_target_properties(motionopt_vdb PROPERTIES CXX_VISIBILITY_PRESET hidden
                                               VISIBILITY_INLINES_HIDDEN ON)
