// Opens the vdb backend's module (geometry/vdb/vdb_backend.h) on first use, once per process.
#pragma once

#include "geometry/vdb/vdb_backend.h"

namespace motionopt {

// The module is looked for beside the binary that holds this code (an installed Python
// package keeps it beside its extension module), then where the build put it. Throws
// std::runtime_error naming the files tried and what the dynamic linker said. Thread-safe.
const VdbBackend& vdb_backend();

}  // namespace motionopt
