# CGAL backend ("mesh-exact"): the slow, exact reference on closed meshes.
# Uses only header-only types of geometry/ (TriangleMesh, SignedDistance), so it does not
# link motionopt_geometry; the factory (motionopt_sdf) does.
motionopt_library(motionopt_geometry_cgal
  SOURCES cgal_signed_distance.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS CGAL::CGAL)
