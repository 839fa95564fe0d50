// MJCF (MuJoCo XML) -> ModelSpec -> Model. Errors are std::runtime_error whose message
// starts with the file name and names the body and attribute at fault.
#pragma once

#include <string>

#include "kinematics/model.h"

namespace motionopt {

ModelSpec parse_mjcf_file(const std::string& path);
// `source_name` is used in messages; `base_dir` resolves mesh files.
ModelSpec parse_mjcf_string(const std::string& xml, const std::string& source_name,
                            const std::string& base_dir);
Model load_mjcf(const std::string& path);

}  // namespace motionopt
