// The motion of a command and the body constraints that go with it, as PARC's
// run_optimize_motions.py chooses them.
#pragma once

#include <string>

#include "experiments/app/config.h"
#include "geometry/terrain.h"
#include "io/motion_file.h"
#include "optim/approx_body_constraints.h"
#include "optim/body_point_layout.h"

namespace motionopt {

// Throws UsageError for a missing file or a manifest given where one motion is expected.
MotionFile load_motion(const std::string& path, const Model& model);

// PARC's frame_stride: keeps frames 0, s, 2s, ... (and their contacts); a constraint's
// start becomes ceil(start / s) and its end floor(end / s). The fps of the file written
// afterwards is fps // s (PARC); the optimization keeps the source fps for JERK's dt,
// as PARC's hard-coded 1/30 does.
void apply_frame_stride(int stride, MotionFrames& motion, BodyConstraints& constraints);

// "closest" or "parc" (Config::body_constraint_projection) as the optimizer's option; throws
// UsageError naming `where` for anything else.
ApproxBodyConstraintOptions constraint_options_for(const std::string& projection,
                                                   const std::string& where);

enum class ConstraintSource { kNone, kExplicitFile, kConfigFile, kComputed, kInputFile };
const char* constraint_source_name(ConstraintSource source);

// In order: `explicit_path` (--constraints), config.body_constraints_file, recomputed from
// the contact labels when config.auto_compute_body_constraints, else the input file's
// misc_data["opt:body_constraints"], else none. Frames are those of the full-rate motion.
// `body_points` (the optimizer's) give recomputed constraints the sole rule on bodies whose
// first geom is neither a sphere nor a box.
BodyConstraints choose_body_constraints(const Config& config, const std::string& explicit_path,
                                        const MotionFile& input, const Model& model,
                                        const Terrain& terrain, ConstraintSource* source,
                                        const BodyPoints* body_points = nullptr);

}  // namespace motionopt
