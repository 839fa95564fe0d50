# Exporters for seeing results: glTF binary (tinygltf), BVH, the self-contained HTML viewer.
find_package(TinyGLTF CONFIG QUIET)
if(NOT TinyGLTF_FOUND)
  message(WARNING "motionopt: tinygltf not found (Debian: apt-get install libtinygltf-dev); "
                  "motionopt_export and the export/view commands are not built")
  return()
endif()

file(GLOB EXPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
motionopt_library(motionopt_export SOURCES ${EXPORT_SOURCES}
  PUBLIC_LIBS motionopt_kinematics motionopt_geometry motionopt_io
  PRIVATE_LIBS TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
# Where the viewer bundle is looked for (experiments/viewer/CMakeLists.txt builds the first).
target_compile_definitions(motionopt_export PRIVATE
  MOTIONOPT_VIEWER_BUNDLE_BUILT="${PROJECT_BINARY_DIR}/experiments/viewer/viewer.bundle.js"
  MOTIONOPT_VIEWER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/experiments/viewer")
