file(GLOB KINEMATICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
motionopt_library(motionopt_kinematics SOURCES ${KINEMATICS_SOURCES}
  PUBLIC_LIBS Eigen3::Eigen TBB::tbb pugixml::pugixml)
