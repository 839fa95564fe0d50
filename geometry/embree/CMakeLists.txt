# Embree 3 backend: exact closest points (signed distance, surface projection). Its sign and
# union surface come from the core (geometry/solid_mesh.h).
motionopt_library(motionopt_geometry_embree
  SOURCES embree_mesh_query.cpp embree_signed_distance.cpp open_mesh_distance_bound.cpp
    surface_projection.cpp
  PUBLIC_LIBS Eigen3::Eigen motionopt_geometry
  PRIVATE_LIBS embree)
