// The C++ objects behind the Python classes, and how a binding gets them from an argument.
#pragma once

#include <memory>
#include <string>

#include "geometry/signed_distance.h"
#include "geometry/terrain.h"
#include "io/motion_file.h"
#include "kinematics/model.h"
#include "python/bindings/conversions.h"

namespace motionopt::python {

// motionopt.Terrain: the terrain and the SDF backend built for it (which may hold references
// into the terrain, so both are kept together and never moved).
struct TerrainHandle {
  std::shared_ptr<const Terrain> terrain;
  std::shared_ptr<const SignedDistance> sdf;
  std::string backend;  // as resolved (make_terrain_sdf turns "auto" into a backend)
};

// The terrain with its SDF for `config`'s terrain keys (backend and options).
TerrainHandle make_terrain_handle(Terrain terrain, const TerrainConfig& config);

// A motion argument: a motionopt.Motion or motionopt.MotionFile (else WrongType), checked
// against the model as a loaded file is (validate_loaded_motion: contacts per body, unit
// quaternions), so it behaves exactly like the same motion read from a file.
MotionFile motion_file_argument(py::handle obj, const Model& model, const std::string& name);
// Params given as (root_pos, root_exp_map, joint_dof) arrays, checked against the model.
MotionParams params_argument(py::handle obj, const Model& model, const std::string& name);
bool is_params_tuple(py::handle obj);

void bind_character(py::module_& m);
void bind_terrain(py::module_& m);
void bind_optimize(py::module_& m);

}  // namespace motionopt::python
