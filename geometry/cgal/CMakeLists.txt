# CGAL backend ("mesh-exact"): the slow, exact reference on meshes. Its sign and union
# surface come from the core (geometry/solid_mesh.h).
motionopt_library(motionopt_geometry_cgal
  SOURCES cgal_signed_distance.cpp
  PUBLIC_LIBS Eigen3::Eigen motionopt_geometry
  PRIVATE_LIBS CGAL::CGAL)
