# Body points from a skinned glTF character (tinygltf stays inside skin_points.cpp).
find_package(TinyGLTF CONFIG QUIET)
if(NOT TinyGLTF_FOUND)
  message(WARNING "motionopt: tinygltf not found; char_point_samples.skin is not available")
  return()
endif()
motionopt_library(motionopt_geometry_skin SOURCES skin_points.cpp
  PUBLIC_LIBS motionopt_geometry motionopt_kinematics
  PRIVATE_LIBS TinyGLTF::TinyGLTF)
