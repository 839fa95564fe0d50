# MJCF scenes as terrain: the reader (pugixml) and hfield PNGs (libpng).
find_package(PNG REQUIRED)
motionopt_library(motionopt_geometry_scene
  SOURCES mjcf_scene.cpp png_gray.cpp generated_level.cpp
  PUBLIC_LIBS motionopt_geometry
  PRIVATE_LIBS motionopt_kinematics pugixml::pugixml PNG::PNG)
