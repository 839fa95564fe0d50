// Writes a PickleValue as a protocol 4 pickle that Python's pickle.load (with numpy for
// arrays) reads back into the same structure. Arrays are written the way numpy 1.x pickles
// them (numpy.core.multiarray._reconstruct + BUILD), so the raw bytes round-trip exactly.
#pragma once

#include <string>

#include "io/pickle_value.h"

namespace motionopt {

std::string write_pickle(const PickleValue& value);

}  // namespace motionopt
