# Core geometry needs only Eigen and TBB (mesh files are read by our own parsers); each heavy library sits in
# a subfolder with a target of its own.
file(GLOB GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER GEOMETRY_SOURCES EXCLUDE REGEX "(sdf_factory|vdb_backend_loader)\\.cpp$")
motionopt_library(motionopt_geometry SOURCES ${GEOMETRY_SOURCES}
  PUBLIC_LIBS Eigen3::Eigen TBB::tbb motionopt_kinematics)

foreach(backend vdb embree cgal scene)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    add_subdirectory(${backend})
  endif()
endforeach()

# Body points from a skinned glTF character (tinygltf).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/skin/CMakeLists.txt)
  add_subdirectory(skin)
endif()

# The factory that picks a backend by name links every backend.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sdf_factory.cpp)
  # "vdb" through its module, opened on first use (geometry/vdb_backend_loader.h).
  motionopt_library(motionopt_sdf SOURCES sdf_factory.cpp vdb_backend_loader.cpp
    PUBLIC_LIBS motionopt_geometry
    PRIVATE_LIBS motionopt_geometry_embree motionopt_geometry_cgal ${CMAKE_DL_LIBS})
  target_compile_definitions(motionopt_sdf PRIVATE
    MOTIONOPT_VDB_MODULE="$<TARGET_FILE:motionopt_vdb>")
  add_dependencies(motionopt_sdf motionopt_vdb)
endif()
