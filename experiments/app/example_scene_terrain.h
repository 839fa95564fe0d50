// The bundled example's MJCF scene terrain (scene_terrain.xml): the walk's stairs as
// overlapping boxes (each step runs on to the end of the platform, all of them through the
// floor plane), a rubble patch of overlapping rotated solids beside the path and a ramp.
// Only analytic solids, so every backend takes it, "primitives" exactly. Generated here,
// deterministic.
#pragma once

#include <string>

namespace motionopt {

std::string example_scene_terrain_xml();
// Config for the scene terrain run (example_scene.yaml).
std::string example_scene_config();

}  // namespace motionopt
