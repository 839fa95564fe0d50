// libFuzzer target for the motion file parsers on top of the pickle reader: bytes as a PARC
// ms file, a MimicKit file and a JSON motion, for a small 3-body character. Any input either
// loads into a motion that passes validation or throws one of our errors; a loaded file must
// write and load again.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "io/json_motion_file.h"
#include "io/mimickit_file.h"
#include "io/parc_motion_file.h"
#include "io/pickle_reader.h"
#include "io/pickle_writer.h"

namespace {

const motionopt::Model& fuzz_model() {
  static const motionopt::Model model = [] {
    motionopt::ModelSpec spec;
    spec.name = "fuzz";
    motionopt::Body root;
    root.name = "root";
    root.joint = motionopt::JointType::kRoot;
    motionopt::Body hinge;
    hinge.name = "hinge";
    hinge.parent = 0;
    hinge.joint = motionopt::JointType::kHinge;
    hinge.local_pos = motionopt::Vec3(0, 0, 0.5);
    hinge.num_dofs = 1;
    hinge.dof_offset = 0;
    motionopt::Body ball;
    ball.name = "ball";
    ball.parent = 1;
    ball.joint = motionopt::JointType::kSpherical;
    ball.local_pos = motionopt::Vec3(0, 0, 0.4);
    ball.num_dofs = 3;
    ball.dof_offset = 1;
    spec.bodies = {root, hinge, ball};
    return motionopt::Model(spec);
  }();
  return model;
}

template <typename Load>
void check(Load load, motionopt::MotionFileFormat) {
  const motionopt::Model& model = fuzz_model();
  motionopt::MotionFile file;
  try {
    file = load();
  } catch (const std::invalid_argument&) {
    return;
  } catch (const motionopt::PickleError&) {
    return;
  }
  // What loads is valid and writes back in every format.
  motionopt::validate_motion(model, file.motion, "fuzz");
  try {
    const std::string ms = motionopt::parc_ms_bytes_from_sections(motionopt::parc_sections_from_motion_file(file, model));
    motionopt::motion_file_from_parc_sections(motionopt::parc_sections_from_ms_bytes(ms, "rewritten"), model, "rewritten");
  } catch (const std::invalid_argument& e) {
    // A double beyond float32's range cannot go into a float32 ms file: refused, not inf.
    if (std::string(e.what()).find("does not fit in float32") == std::string::npos) throw;
  }
  try {
    motionopt::motion_file_from_json(motionopt::json_from_motion_file(file, model), model, "rewritten.json");
  } catch (const std::invalid_argument& e) {
    // Opaque misc values that JSON cannot hold (bytes, NaN, deep nesting) are the only
    // allowed failure.
    const std::string what = e.what();
    if (what.find("JSON") == std::string::npos && what.find("deeper") == std::string::npos &&
        what.find("does not fit in float32") == std::string::npos) {
      std::fprintf(stderr, "unexpected JSON rewrite error: %.*s\n", static_cast<int>(what.size()), what.data());
      std::abort();
    }
  }
  motionopt::mimickit_from_motion_file(file, model);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const motionopt::Model& model = fuzz_model();
  if (!input.empty() && input[0] == '{') {
    check([&] { return motionopt::motion_file_from_json(input, model, "fuzz.json"); },
          motionopt::MotionFileFormat::kJson);
    return 0;
  }
  check([&] { return motionopt::motion_file_from_parc_sections(motionopt::parc_sections_from_ms_bytes(input, "fuzz"), model, "fuzz"); },
        motionopt::MotionFileFormat::kParcMs);
  check([&] { return motionopt::motion_file_from_mimickit(motionopt::read_pickle(input, "fuzz"), model, "fuzz"); },
        motionopt::MotionFileFormat::kMimicKit);
  return 0;
}
