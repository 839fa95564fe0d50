// MimicKit motion files (NOTES-ecosystem.md section 2): a pickle dict {loop_mode: 0 CLAMP /
// 1 WRAP, fps, frames: [T][3 + 3 + D]} with root position, root exp map and the joint dofs in
// the model's depth-first order, as plain lists (MimicKit) or a numpy array (other tools).
// No contacts, no terrain.
#pragma once

#include <string>

#include "io/motion_file.h"
#include "io/pickle_value.h"

namespace motionopt {

MotionFile read_mimickit_file(const std::string& path, const Model& model);
// Writes plain lists of floats as MimicKit does; reuses file.exact_frames when they still
// match file.motion (exact_frames_match), else converts through the model.
void write_mimickit_file(const std::string& path, const MotionFile& file, const Model& model,
                         const WriteOptions& options = {});

MotionFile motion_file_from_mimickit(const PickleValue& root, const Model& model, const std::string& what);
PickleValue mimickit_from_motion_file(const MotionFile& file, const Model& model);

bool is_mimickit_root(const PickleValue& root);

}  // namespace motionopt
