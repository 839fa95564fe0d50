// A pickle reader (protocols 2 to 5) that never executes anything: it understands the
// opcodes CPython emits for None, bool, int, float, str, bytes, list, tuple, dict, the memo
// and frames, and rebuilds only an allow-list of globals (numpy arrays, dtypes and scalars,
// plus plain objects of allowed classes from their state dict). Every other global is an
// error naming it. Every length, index and shape is checked against the bytes that remain,
// so hostile input gives a PickleError with the byte offset, never a huge allocation.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/pickle_value.h"

namespace motionopt {

class PickleError : public std::runtime_error {
 public:
  // `what` names the source (file or field), the offset and the problem.
  PickleError(const std::string& source, size_t offset, const std::string& problem);
  size_t offset() const { return offset_; }
  const std::string& problem() const { return problem_; }

 private:
  size_t offset_;
  std::string problem_;
};

struct PickleReadOptions {
  // Plain classes rebuilt as PickleValue objects, "module.Name"; "*.Name" matches any module.
  std::vector<std::string> object_classes = {"*.BodyConstraint"};
  int max_depth = 100;  // nesting of containers in the result
  // Bounds the result size when memo references repeat shared values (values per input byte).
  size_t max_values_per_byte = 8;
};

// `source` names the data in error messages (a file path, or a field for nested pickles).
PickleValue read_pickle(const std::string& data, const std::string& source,
                        const PickleReadOptions& options = {});
PickleValue read_pickle_file(const std::string& path, const PickleReadOptions& options = {});

// Reads a whole file into memory; throws std::runtime_error naming it on failure.
std::string read_file_bytes(const std::string& path);

}  // namespace motionopt
