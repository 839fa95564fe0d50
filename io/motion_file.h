// One entry point for motion files: PARC ms pickles, MimicKit pickles and our JSON layout.
// Reading validates against the character model and throws std::invalid_argument naming the
// file and field; writing goes through a temporary file renamed into place.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry/heightfield.h"
#include "io/pickle_value.h"
#include "kinematics/body_constraint.h"
#include "kinematics/model.h"
#include "kinematics/motion.h"

namespace motionopt {

enum class MotionFileFormat {
  kAuto,      // by extension (.json) and content (ms or MimicKit keys); kParcMs for new .pkl
  kParcMs,    // PARC's pickle: {motion_data, terrain_data, misc_data}, each a nested pickle
  kMimicKit,  // MimicKit's pickle: {loop_mode, fps, frames}
  kJson,      // the ms structure and keys as JSON, arrays as nested lists
};

const char* motion_file_format_name(MotionFileFormat format);

struct MotionFile {
  MotionFrames motion;
  std::optional<Heightfield> terrain;
  BodyConstraints body_constraints;  // one list per body when has_body_constraints
  bool has_body_constraints = false;
  std::vector<Vec3> path_nodes;  // misc_data["path_nodes"] [N, 3]
  bool has_path_nodes = false;
  // Other misc_data entries, kept opaque so a rewrite preserves them (a dict).
  PickleValue misc_extra = PickleValue::dict();
  bool misc_is_none = false;  // the ms file held None rather than a misc dict
  // Element type of the ms arrays as read; written back the same so float32 stays float32.
  DType array_dtype = DType::kFloat32;
  // MimicKit frames exactly as read ([T][6 + D]); reused when writing MimicKit again as long
  // as `motion` still equals them (checked), so MimicKit -> ms -> MimicKit is bit for bit.
  // Carried through ms and JSON files in misc_data[kExactFramesKey].
  std::optional<MotionParams> exact_frames;
  std::string source;  // the path read, for messages
};

// misc_data key under which exact_frames travel in ms and JSON files.
inline constexpr const char* kExactFramesKey = "motionopt:mimickit_frames";

struct WriteOptions {
  bool force = false;                // allow overwriting one of `inputs`
  std::vector<std::string> inputs;   // paths read to produce this file
  int json_indent = -1;              // -1: compact JSON
};

// True when the file at `path` with bytes `data` is JSON: a .json extension, or bytes that
// start like JSON ('{', '[' or whitespace; a pickle never does).
bool is_json_file(const std::string& path, const std::string& data);

// Detects the format from the extension and, for pickles, the top-level keys.
MotionFileFormat detect_motion_file_format(const std::string& path);

MotionFile read_motion_file(const std::string& path, const Model& model,
                            MotionFileFormat format = MotionFileFormat::kAuto);
void write_motion_file(const std::string& path, const MotionFile& file, const Model& model,
                       MotionFileFormat format = MotionFileFormat::kAuto,
                       const WriteOptions& options = {});

// Checks done on every load, in place: at least one frame, finite values, quaternions unit
// within 1e-3 (drift beyond float32 rounding, 1e-6, is normalised away; larger is an error),
// contacts per contact body expanded to per-body columns (SPEC "Contacts per body"), then
// validate_motion. `what` is the file name for messages.
void validate_loaded_motion(const Model& model, MotionFrames& motion, const std::string& what);
// Body constraints: one list per body, frames within the motion, finite points.
void validate_body_constraints(const Model& model, const BodyConstraints& constraints,
                               int num_frames, const std::string& what);

// Expands a frame of contacts given per contact body to one column per body; widths equal
// to num_bodies pass unchanged; others throw naming both accepted widths and the actual one.
std::vector<double> contacts_per_body(const Model& model, const std::vector<double>& contacts,
                                      const std::string& what);

// True when file.exact_frames converted through the model reproduce file.motion (root
// position exactly, rotations to float32), i.e. the exact frames are not stale.
bool exact_frames_match(const Model& model, const MotionFile& file);

LoopMode loop_mode_from_int(int64_t value, const std::string& what);
LoopMode loop_mode_from_string(const std::string& value, const std::string& what);
const char* loop_mode_string(LoopMode mode);  // "CLAMP" / "WRAP" as PARC writes

}  // namespace motionopt
