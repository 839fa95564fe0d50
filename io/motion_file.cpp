#include "io/motion_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "io/json_motion_file.h"
#include "io/mimickit_file.h"
#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"

namespace motionopt {

const char* motion_file_format_name(MotionFileFormat format) {
  switch (format) {
    case MotionFileFormat::kAuto: return "auto";
    case MotionFileFormat::kParcMs: return "PARC ms";
    case MotionFileFormat::kMimicKit: return "MimicKit";
    case MotionFileFormat::kJson: return "JSON";
  }
  return "?";
}

LoopMode loop_mode_from_int(int64_t value, const std::string& what) {
  if (value == 0) return LoopMode::kClamp;
  if (value == 1) return LoopMode::kWrap;
  throw std::invalid_argument(what + ": unknown loop_mode " + std::to_string(value) +
                              " (expected 0 CLAMP or 1 WRAP)");
}

LoopMode loop_mode_from_string(const std::string& value, const std::string& what) {
  if (value == "CLAMP") return LoopMode::kClamp;
  if (value == "WRAP") return LoopMode::kWrap;
  throw std::invalid_argument(what + ": unknown loop_mode '" + value + "' (expected CLAMP or WRAP)");
}

const char* loop_mode_string(LoopMode mode) { return mode == LoopMode::kWrap ? "WRAP" : "CLAMP"; }

std::vector<double> contacts_per_body(const Model& model, const std::vector<double>& contacts,
                                      const std::string& what) {
  const size_t bodies = static_cast<size_t>(model.num_bodies());
  const std::vector<int>& contact_bodies = model.contact_body_indices();
  if (contacts.size() == bodies) return contacts;
  if (contacts.size() == contact_bodies.size()) {
    std::vector<double> out(bodies, 0.0);
    for (size_t k = 0; k < contact_bodies.size(); ++k) out[contact_bodies[k]] = contacts[k];
    return out;
  }
  throw std::invalid_argument(what + ": expected " + std::to_string(bodies) +
                              " contact values (one per body) or " +
                              std::to_string(contact_bodies.size()) +
                              " (one per contact body), got " + std::to_string(contacts.size()));
}

namespace {

// Unit within 1e-3 or an error; drift beyond float32 rounding (1e-6) is normalised away,
// smaller drift is left alone so float32 files round-trip bit for bit.
void check_unit(Quat& q, const std::string& what, const std::string& field, int frame) {
  if (!q.coeffs().allFinite()) {
    throw std::invalid_argument(what + ": " + field + ": non-finite quaternion at frame " + std::to_string(frame));
  }
  const double n = q.norm();
  if (std::fabs(n - 1.0) > 1e-3) {
    throw std::invalid_argument(what + ": " + field + ": quaternion at frame " + std::to_string(frame) +
                                " has norm " + std::to_string(n) + ", expected unit within 1e-3");
  }
  if (std::fabs(n - 1.0) > 1e-6) q.coeffs() /= n;
}

}  // namespace

void validate_loaded_motion(const Model& model, MotionFrames& motion, const std::string& what) {
  const int frames = motion.num_frames();
  if (frames == 0) throw std::invalid_argument(what + ": root_pos: zero-length motion (no frames)");
  if (!std::isfinite(motion.fps) || !(motion.fps > 0.0)) {
    throw std::invalid_argument(what + ": fps: expected a positive finite number, got " + std::to_string(motion.fps));
  }
  if (static_cast<int>(motion.root_rot.size()) != frames || static_cast<int>(motion.joint_rot.size()) != frames) {
    validate_motion(model, motion, what);  // names the field and both counts
  }
  for (int t = 0; t < frames; ++t) {
    if (!motion.root_pos[t].allFinite()) {
      throw std::invalid_argument(what + ": root_pos: non-finite value at frame " + std::to_string(t));
    }
    check_unit(motion.root_rot[t], what, "root_rot", t);
    for (size_t j = 0; j < motion.joint_rot[t].size(); ++j) {
      const std::string body = j + 1 < static_cast<size_t>(model.num_bodies()) ? model.body(static_cast<int>(j) + 1).name : "?";
      check_unit(motion.joint_rot[t][j], what, "joint_rot (body " + body + ")", t);
    }
  }
  if (!motion.contacts.empty()) {
    if (static_cast<int>(motion.contacts.size()) != frames) validate_motion(model, motion, what);
    for (int t = 0; t < frames; ++t) {
      motion.contacts[t] = contacts_per_body(model, motion.contacts[t], what + ": body_contacts at frame " + std::to_string(t));
      for (double c : motion.contacts[t]) {
        if (!std::isfinite(c)) {
          throw std::invalid_argument(what + ": body_contacts: non-finite value at frame " + std::to_string(t));
        }
      }
    }
  }
  validate_motion(model, motion, what);
}

void validate_body_constraints(const Model& model, const BodyConstraints& constraints,
                               int num_frames, const std::string& what) {
  if (static_cast<int>(constraints.size()) != model.num_bodies()) {
    throw std::invalid_argument(what + ": body constraints: expected one list per body (" +
                                std::to_string(model.num_bodies()) + "), got " +
                                std::to_string(constraints.size()));
  }
  for (int b = 0; b < model.num_bodies(); ++b) {
    for (size_t k = 0; k < constraints[b].size(); ++k) {
      const BodyConstraint& c = constraints[b][k];
      const std::string field = what + ": body constraints: body " + model.body(b).name + " entry " + std::to_string(k);
      if (c.start_frame < 0 || c.end_frame < c.start_frame || (num_frames >= 0 && c.end_frame >= num_frames)) {
        throw std::invalid_argument(field + ": frames " + std::to_string(c.start_frame) + ".." +
                                    std::to_string(c.end_frame) + " are not within 0.." +
                                    std::to_string(num_frames - 1));
      }
      if (!c.point.allFinite()) throw std::invalid_argument(field + ": point is not finite");
    }
  }
}

bool exact_frames_match(const Model& model, const MotionFile& file) {
  if (!file.exact_frames) return false;
  const MotionParams& p = *file.exact_frames;
  const MotionFrames& m = file.motion;
  if (p.num_frames() != m.num_frames() || p.joint_dof.cols() != model.num_dofs()) return false;
  MotionFrames rebuilt;
  try {
    rebuilt = motion_from_params(model, p, m);
  } catch (const std::exception&) {
    return false;
  }
  auto f32 = [](double v) { return static_cast<float>(v); };
  for (int t = 0; t < m.num_frames(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (f32(rebuilt.root_pos[t][k]) != f32(m.root_pos[t][k])) return false;
    }
    for (int k = 0; k < 4; ++k) {
      if (f32(rebuilt.root_rot[t].coeffs()[k]) != f32(m.root_rot[t].coeffs()[k])) return false;
    }
    if (rebuilt.joint_rot[t].size() != m.joint_rot[t].size()) return false;
    for (size_t j = 0; j < m.joint_rot[t].size(); ++j) {
      for (int k = 0; k < 4; ++k) {
        if (f32(rebuilt.joint_rot[t][j].coeffs()[k]) != f32(m.joint_rot[t][j].coeffs()[k])) return false;
      }
    }
  }
  return true;
}

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// A pickle starts with an opcode (0x80 PROTO for protocols 2+), never with these.
bool starts_like_json(const std::string& data) {
  return !data.empty() && std::string_view("{[ \t\r\n").find(data[0]) != std::string_view::npos;
}

MotionFileFormat pickle_format(const PickleValue& root, const std::string& path) {
  if (is_parc_ms_root(root)) return MotionFileFormat::kParcMs;
  if (is_mimickit_root(root)) return MotionFileFormat::kMimicKit;
  throw std::invalid_argument(path + ": not a motion file: a pickle without motion_data (PARC ms) "
                              "or frames (MimicKit) keys");
}

}  // namespace

bool is_json_file(const std::string& path, const std::string& data) {
  return lower_extension(path) == ".json" || starts_like_json(data);
}

MotionFileFormat detect_motion_file_format(const std::string& path) {
  if (lower_extension(path) == ".json") return MotionFileFormat::kJson;
  const std::string data = read_file_bytes(path);
  if (starts_like_json(data)) return MotionFileFormat::kJson;
  return pickle_format(read_pickle(data, path), path);
}

MotionFile read_motion_file(const std::string& path, const Model& model, MotionFileFormat format) {
  if (format == MotionFileFormat::kAuto && lower_extension(path) == ".json") {
    format = MotionFileFormat::kJson;
  }
  switch (format) {
    case MotionFileFormat::kParcMs: return read_parc_motion_file(path, model);
    case MotionFileFormat::kMimicKit: return read_mimickit_file(path, model);
    case MotionFileFormat::kJson: return read_json_motion_file(path, model);
    case MotionFileFormat::kAuto: break;
  }
  // Detection needs the bytes and the outer pickle; read and parse them once for both.
  const std::string data = read_file_bytes(path);
  if (starts_like_json(data)) {
    MotionFile f = motion_file_from_json(data, model, path);
    f.source = path;
    return f;
  }
  const PickleValue root = read_pickle(data, path);
  if (pickle_format(root, path) == MotionFileFormat::kMimicKit) {
    return motion_file_from_mimickit(root, model, path);
  }
  return motion_file_from_parc_sections(parc_sections_from_ms_root(root, path), model, path);
}

void write_motion_file(const std::string& path, const MotionFile& file, const Model& model,
                       MotionFileFormat format, const WriteOptions& options) {
  if (format == MotionFileFormat::kAuto) {
    format = lower_extension(path) == ".json" ? MotionFileFormat::kJson : MotionFileFormat::kParcMs;
  }
  switch (format) {
    case MotionFileFormat::kParcMs: write_parc_motion_file(path, file, model, options); return;
    case MotionFileFormat::kMimicKit: write_mimickit_file(path, file, model, options); return;
    case MotionFileFormat::kJson: write_json_motion_file(path, file, model, options); return;
    case MotionFileFormat::kAuto: break;
  }
}

}  // namespace motionopt
