# Loss terms, the evaluator, Adam and PARC's optimization drivers.
file(GLOB OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Link the SDF factory and Embree projector only once their modules provide them.
set(OPTIM_PUBLIC motionopt_kinematics motionopt_geometry)
if(TARGET motionopt_sdf)
  list(APPEND OPTIM_PUBLIC motionopt_sdf)
endif()
set(OPTIM_PRIVATE nlohmann_json::nlohmann_json)
if(TARGET motionopt_geometry_embree)
  list(APPEND OPTIM_PRIVATE motionopt_geometry_embree)
endif()
motionopt_library(motionopt_optim SOURCES ${OPTIM_SOURCES}
  PUBLIC_LIBS ${OPTIM_PUBLIC} TBB::tbb
  PRIVATE_LIBS ${OPTIM_PRIVATE})
