#include "io/mimickit_file.h"

#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/numpy_array.h"
#include "io/pickle_reader.h"
#include "io/pickle_writer.h"

namespace motionopt {

bool is_mimickit_root(const PickleValue& root) {
  return root.is(PickleKind::kDict) && root.find("frames") != nullptr && root.find("motion_data") == nullptr;
}

MotionFile motion_file_from_mimickit(const PickleValue& root, const Model& model, const std::string& what) {
  if (!is_mimickit_root(root)) {
    throw std::invalid_argument(what + ": frames: missing: not a MimicKit motion (expected keys loop_mode, fps, frames)");
  }
  MotionFile out;
  out.source = what;
  const int dofs = model.num_dofs();
  const int width = 6 + dofs;
  const PickleValue& frames_value = *root.find("frames");
  NdArray frames = ndarray_from_value(frames_value, DType::kFloat64, what + ": frames");
  if (frames.ndim() == 2 && frames.shape[0] == 0) {
    throw std::invalid_argument(what + ": frames: zero-length motion (no frames)");
  }
  if (frames.ndim() == 1 && frames.shape[0] == 0) {
    throw std::invalid_argument(what + ": frames: zero-length motion (no frames)");
  }
  require_shape(frames, {-1, width}, what + ": frames",
                "frames, 3 root position + 3 root exp map + " + std::to_string(dofs) + " dofs of " + model.name());
  const int64_t count = frames.shape[0];
  const std::vector<double> d = frames.to_doubles();
  for (size_t i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d[i])) {
      throw std::invalid_argument(what + ": frames: non-finite value at frame " + std::to_string(i / width) +
                                  ", column " + std::to_string(i % width));
    }
  }
  MotionParams p = MotionParams::zeros(static_cast<int>(count), dofs);
  for (int64_t t = 0; t < count; ++t) {
    for (int k = 0; k < 3; ++k) p.root_pos(t, k) = d[t * width + k];
    for (int k = 0; k < 3; ++k) p.root_exp_map(t, k) = d[t * width + 3 + k];
    for (int k = 0; k < dofs; ++k) p.joint_dof(t, k) = d[t * width + 6 + k];
  }
  MotionFrames like;
  const PickleValue* fps = root.find("fps");
  if (!fps) throw std::invalid_argument(what + ": fps: missing");
  if (!(fps->is(PickleKind::kInt) || fps->is(PickleKind::kFloat) || fps->is(PickleKind::kArray))) {
    throw std::invalid_argument(what + ": fps: expected a number, got a " + std::string(pickle_kind_name(fps->kind())));
  }
  like.fps = fps->is(PickleKind::kArray) ? fps->as_array().to_doubles().at(0) : fps->as_number();
  const PickleValue* loop = root.find("loop_mode");
  if (!loop) throw std::invalid_argument(what + ": loop_mode: missing");
  if (loop->is(PickleKind::kInt)) {
    like.loop_mode = loop_mode_from_int(loop->as_int(), what + ": loop_mode");
  } else if (loop->is(PickleKind::kString)) {
    like.loop_mode = loop_mode_from_string(loop->as_string(), what + ": loop_mode");
  } else {
    throw std::invalid_argument(what + ": loop_mode: expected an int (0 CLAMP, 1 WRAP), got a " +
                                std::string(pickle_kind_name(loop->kind())));
  }
  if (!std::isfinite(like.fps) || !(like.fps > 0)) {
    throw std::invalid_argument(what + ": fps: expected a positive finite number, got " + std::to_string(like.fps));
  }
  like.root_pos.assign(count, Vec3::Zero());
  like.root_rot.assign(count, Quat::Identity());
  like.joint_rot.assign(count, std::vector<Quat>(model.num_bodies() - 1, Quat::Identity()));
  out.motion = motion_from_params(model, p, like);
  out.motion.contacts.clear();
  out.exact_frames = std::move(p);
  out.misc_is_none = true;
  validate_loaded_motion(model, out.motion, what);
  return out;
}

PickleValue mimickit_from_motion_file(const MotionFile& file, const Model& model) {
  const MotionParams params = exact_frames_match(model, file) ? *file.exact_frames
                                                             : params_from_motion(model, file.motion);
  PickleValue root = PickleValue::dict();
  root.set("loop_mode", PickleValue::integer(file.motion.loop_mode == LoopMode::kWrap ? 1 : 0));
  const double fps = file.motion.fps;
  root.set("fps", std::floor(fps) == fps && std::fabs(fps) < 1e9 ? PickleValue::integer(static_cast<int64_t>(fps))
                                                               : PickleValue::floating(fps));
  PickleValue frames = PickleValue::list();
  for (int t = 0; t < params.num_frames(); ++t) {
    std::vector<PickleValue> row;
    row.reserve(6 + params.joint_dof.cols());
    for (int k = 0; k < 3; ++k) row.push_back(PickleValue::floating(params.root_pos(t, k)));
    for (int k = 0; k < 3; ++k) row.push_back(PickleValue::floating(params.root_exp_map(t, k)));
    for (int k = 0; k < params.joint_dof.cols(); ++k) row.push_back(PickleValue::floating(params.joint_dof(t, k)));
    frames.append(PickleValue::list(std::move(row)));
  }
  root.set("frames", std::move(frames));
  return root;
}

MotionFile read_mimickit_file(const std::string& path, const Model& model) {
  return motion_file_from_mimickit(read_pickle_file(path), model, path);
}

void write_mimickit_file(const std::string& path, const MotionFile& file, const Model& model,
                         const WriteOptions& options) {
  refuse_overwriting_input(path, options.inputs, options.force);
  write_file_atomically(path, write_pickle(mimickit_from_motion_file(file, model)));
}

}  // namespace motionopt
