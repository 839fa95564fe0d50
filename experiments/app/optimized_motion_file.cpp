#include "experiments/app/optimized_motion_file.h"

#include <cmath>

namespace motionopt {

MotionFile optimized_motion_file(const MotionFile& input, const MotionFrames& optimized,
                                 const BodyConstraints& constraints, int frame_stride) {
  MotionFile output = input;
  output.motion = optimized;
  output.motion.fps = frame_stride > 1 ? std::floor(input.motion.fps / frame_stride)  // fps // s
                                       : input.motion.fps;
  output.body_constraints = constraints;
  output.has_body_constraints = !constraints.empty();
  output.exact_frames.reset();
  return output;
}

}  // namespace motionopt
