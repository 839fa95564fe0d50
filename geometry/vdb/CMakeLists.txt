# OpenVDB backend ("vdb"): narrow-band level set of a closed mesh, cached as .vdb files.
# Uses only header-only types of geometry/ (TriangleMesh, SignedDistance), so it does not
# link motionopt_geometry; the factory (motionopt_sdf) does.
motionopt_library(motionopt_geometry_vdb
  SOURCES vdb_signed_distance.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS OpenVDB::openvdb TBB::tbb)
