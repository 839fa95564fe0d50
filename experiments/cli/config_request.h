// Turning the shared config flags into a loaded Config (file, then --set overrides) and
// printing its notes.
#pragma once

#include "experiments/app/config.h"
#include "experiments/cli/commands.h"

namespace motionopt {

// Defaults when no --config was given; notes go to stderr.
Config load_config_with_overrides(const ConfigOptions& options);

}  // namespace motionopt
