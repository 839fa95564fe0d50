// libFuzzer target: any bytes either read into a value tree or give a PickleError; a value
// that reads must survive write_pickle -> read_pickle unchanged.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/pickle_reader.h"
#include "io/pickle_writer.h"

namespace {

void check(const std::string& input);

// ms files nest pickles in bytes values: read those too (one level).
void check_nested(const motionopt::PickleValue& value) {
  if (!value.is(motionopt::PickleKind::kDict)) return;
  for (size_t i = 0; i < value.dict_size(); ++i) {
    const motionopt::PickleValue& v = value.dict_value(i);
    if (v.is(motionopt::PickleKind::kBytes) && !v.as_bytes().empty() && v.as_bytes()[0] == '\x80') {
      check(v.as_bytes());
    }
  }
}

void check(const std::string& input) {
  motionopt::PickleValue value;
  try {
    value = motionopt::read_pickle(input, "fuzz");
  } catch (const motionopt::PickleError&) {
    return;
  }
  const std::string again = motionopt::write_pickle(value);
  motionopt::PickleValue back;
  try {
    back = motionopt::read_pickle(again, "rewritten");
  } catch (const motionopt::PickleError& e) {
    // Re-reading our own output may only fail on the size budget (shared values expanded).
    if (e.problem().find("too many values") == std::string::npos) std::abort();
    return;
  }
  if (!(back == value)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  check(input);
  motionopt::PickleValue outer;
  try {
    outer = motionopt::read_pickle(input, "fuzz");
  } catch (const motionopt::PickleError&) {
    return 0;
  }
  check_nested(outer);
  return 0;
}
