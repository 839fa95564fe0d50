// The file an optimize run writes: its input file with the optimized frames. The command
// line (optimize_job) and the Python module (OptimizeResult.motion_file) both build it here.
#pragma once

#include "io/motion_file.h"

namespace motionopt {

// `input` with `optimized` as its motion at fps // frame_stride (PARC), `constraints` (the
// run's, after the stride) as its body constraints, and no exact frames of the input's.
MotionFile optimized_motion_file(const MotionFile& input, const MotionFrames& optimized,
                                 const BodyConstraints& constraints, int frame_stride);

}  // namespace motionopt
