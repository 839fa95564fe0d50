# libFuzzer targets (clang only): configure a separate build dir with
#   -DCMAKE_CXX_COMPILER=clang++ -DMOTIONOPT_BUILD_FUZZERS=ON
# and run .ci/fuzz.sh. The codec sources are compiled into the fuzzer itself so that they
# carry the coverage instrumentation and the sanitizers.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "MOTIONOPT_BUILD_FUZZERS needs clang (libFuzzer); io fuzzers skipped")
  return()
endif()

set(MOTIONOPT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)

# motionopt_fuzz_target(<target> <libraries...>): the sanitizer flags, the project's include
# root and the libraries for a fuzzer made by add_executable.
function(motionopt_fuzz_target target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${MOTIONOPT_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${MOTIONOPT_FUZZ_FLAGS})
  target_link_libraries(${target} PRIVATE ${ARGN})
endfunction()

add_executable(motionopt_pickle_fuzzer
  pickle_reader_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/io/pickle_value.cpp
  ${PROJECT_SOURCE_DIR}/io/pickle_reader.cpp
  ${PROJECT_SOURCE_DIR}/io/pickle_writer.cpp
  ${PROJECT_SOURCE_DIR}/io/printable_text.cpp)
motionopt_fuzz_target(motionopt_pickle_fuzzer motionopt_warnings)

# The motion file parsers with the few kinematics and geometry sources they need.
file(GLOB MOTIONOPT_FUZZ_IO_SOURCES ${PROJECT_SOURCE_DIR}/io/*.cpp)
add_executable(motionopt_motion_file_fuzzer
  motion_file_fuzzer.cpp
  ${MOTIONOPT_FUZZ_IO_SOURCES}
  ${PROJECT_SOURCE_DIR}/kinematics/model.cpp
  ${PROJECT_SOURCE_DIR}/kinematics/motion.cpp
  ${PROJECT_SOURCE_DIR}/kinematics/rotation.cpp
  ${PROJECT_SOURCE_DIR}/geometry/heightfield.cpp)
motionopt_fuzz_target(motionopt_motion_file_fuzzer Eigen3::Eigen nlohmann_json::nlohmann_json motionopt_warnings)

# The MJCF loader with the kinematics it feeds (forward kinematics runs on what loads).
file(GLOB MOTIONOPT_FUZZ_KINEMATICS_SOURCES ${PROJECT_SOURCE_DIR}/kinematics/*.cpp)
add_executable(motionopt_mjcf_fuzzer mjcf_loader_fuzzer.cpp ${MOTIONOPT_FUZZ_KINEMATICS_SOURCES})
motionopt_fuzz_target(motionopt_mjcf_fuzzer Eigen3::Eigen TBB::tbb pugixml::pugixml motionopt_warnings)

# Terrain mesh files (load_mesh: the soup parsers keeping every face, STL corners welded).
# Not run by .ci/fuzz.sh (the soup fuzzer covers the parsers); run it by hand for campaigns.
add_executable(motionopt_mesh_file_fuzzer mesh_file_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_io.cpp ${PROJECT_SOURCE_DIR}/geometry/mesh_soup.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_check.cpp ${PROJECT_SOURCE_DIR}/geometry/mesh_file_precheck.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_file_extension.cpp)
motionopt_fuzz_target(motionopt_mesh_file_fuzzer Eigen3::Eigen motionopt_warnings)

# The character mesh soup reader (our own parsers, all instrumented), run by .ci/fuzz.sh.
add_executable(motionopt_mesh_soup_fuzzer mesh_soup_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_soup.cpp ${PROJECT_SOURCE_DIR}/geometry/mesh_file_precheck.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_file_extension.cpp)
motionopt_fuzz_target(motionopt_mesh_soup_fuzzer Eigen3::Eigen motionopt_warnings)
# The MJCF scene reader (geometry/scene) with the few geometry and kinematics sources it
# needs; meshes and PNGs resolve against a folder that does not exist.
find_package(PNG REQUIRED)
add_executable(motionopt_scene_fuzzer mjcf_scene_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/geometry/scene/mjcf_scene.cpp
  ${PROJECT_SOURCE_DIR}/geometry/scene/png_gray.cpp
  ${PROJECT_SOURCE_DIR}/geometry/solid.cpp
  ${PROJECT_SOURCE_DIR}/geometry/primitive_distance.cpp
  ${PROJECT_SOURCE_DIR}/geometry/ellipsoid_distance.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_io.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_soup.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_check.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_file_precheck.cpp
  ${PROJECT_SOURCE_DIR}/geometry/mesh_file_extension.cpp
  ${PROJECT_SOURCE_DIR}/kinematics/mjcf_attributes.cpp
  ${PROJECT_SOURCE_DIR}/kinematics/rotation.cpp)
motionopt_fuzz_target(motionopt_scene_fuzzer Eigen3::Eigen pugixml::pugixml PNG::PNG
  motionopt_warnings)
