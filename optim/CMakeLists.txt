file(GLOB OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
motionopt_library(motionopt_optim SOURCES ${OPTIM_SOURCES}
  PUBLIC_LIBS motionopt_kinematics motionopt_geometry motionopt_sdf
  PRIVATE_LIBS motionopt_geometry_embree nlohmann_json::nlohmann_json)
