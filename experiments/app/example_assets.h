// The bundled example character, compiled in from example/ (see app/CMakeLists.txt).
#pragma once

namespace motionopt {

// example/humanoid_example.xml; its mesh geom reads meshes/head.obj beside it.
const char* example_mjcf_text();
// example/meshes/head.obj.
const char* example_head_mesh_text();

}  // namespace motionopt
