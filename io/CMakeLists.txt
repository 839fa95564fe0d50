# File formats: pickle codec, PARC ms files, MimicKit motions, JSON.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
motionopt_library(motionopt_io SOURCES ${IO_SOURCES}
  PUBLIC_LIBS motionopt_kinematics motionopt_geometry
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/export/CMakeLists.txt)
  add_subdirectory(export)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt AND MOTIONOPT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
