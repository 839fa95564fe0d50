# Embree 3 backend: exact closest points (signed distance, surface projection).
# Uses only header-only types of geometry/ (TriangleMesh, SignedDistance), so it does not
# link motionopt_geometry; the factory (motionopt_sdf) does.
motionopt_library(motionopt_geometry_embree
  SOURCES embree_mesh_query.cpp embree_signed_distance.cpp surface_projection.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS embree)
