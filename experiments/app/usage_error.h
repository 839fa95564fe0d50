// Errors the user can fix by changing the command line, the config or an input path.
// The command line prints the message as one line on stderr and exits with kUsageExitCode.
#pragma once

#include <stdexcept>
#include <string>

namespace motionopt {

inline constexpr int kUsageExitCode = 2;
inline constexpr int kFailureExitCode = 1;

class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// Ends a command with this exit code after it has reported its own outcome (e.g. a batch in
// which some clips failed); main() prints nothing more.
class ExitStatus : public std::exception {
 public:
  explicit ExitStatus(int code) : code_(code) {}
  int code() const { return code_; }
  const char* what() const noexcept override { return "exit status"; }

 private:
  int code_;
};

// Throws UsageError "<what>: no such file: <path>" unless `path` is a readable file.
void require_readable_file(const std::string& path, const std::string& what);

}  // namespace motionopt
