# motionopt_app: what the command line does, as a library the tests can call.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The bundled example character (MJCF and its head mesh) is compiled in, so
# `motionopt example` works from any folder; example/ stays the one source of truth.
set(EXAMPLE_MJCF_FILE ${PROJECT_SOURCE_DIR}/example/humanoid_example.xml)
set(EXAMPLE_HEAD_MESH_FILE ${PROJECT_SOURCE_DIR}/example/meshes/head.obj)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${EXAMPLE_MJCF_FILE} ${EXAMPLE_HEAD_MESH_FILE})
file(READ ${EXAMPLE_MJCF_FILE} MOTIONOPT_EXAMPLE_MJCF)
file(READ ${EXAMPLE_HEAD_MESH_FILE} MOTIONOPT_EXAMPLE_HEAD_MESH)
configure_file(example_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/example_assets.cpp @ONLY)
list(APPEND APP_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/example_assets.cpp)

set(APP_LIBS)
foreach(lib motionopt_kinematics motionopt_geometry motionopt_geometry_scene motionopt_sdf motionopt_io motionopt_optim)
  if(TARGET ${lib})
    list(APPEND APP_LIBS ${lib})
  endif()
endforeach()

motionopt_library(motionopt_app SOURCES ${APP_SOURCES}
  PUBLIC_LIBS ${APP_LIBS} yaml-cpp nlohmann_json::nlohmann_json TBB::tbb Threads::Threads)
target_compile_definitions(motionopt_app PRIVATE MOTIONOPT_VERSION="${PROJECT_VERSION}")
if(TARGET motionopt_geometry_skin)
  target_link_libraries(motionopt_app PUBLIC motionopt_geometry_skin)
  target_compile_definitions(motionopt_app PRIVATE MOTIONOPT_HAVE_SKIN=1)
endif()
