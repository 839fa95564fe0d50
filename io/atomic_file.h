// Files replaced all at once: the new content goes to a temporary file in the target folder
// and is renamed over the target only when complete, so readers (and a crash) never see a
// half-written file. Also the guard against overwriting one's own input.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace motionopt {

// Streams into "<folder>/.<name>.tmp-XXXXXX"; commit() flushes, syncs and renames it onto
// `path`. Destroyed without commit(), the temporary file is removed and `path` is untouched.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temp_path() const { return temp_path_; }
  // Throws std::runtime_error naming the file on any write, sync or rename failure.
  void commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

void write_file_atomically(const std::string& path, const std::string& contents);

// Removes the temporary files a writer of `path` left when it was killed before commit()
// (".<name>.tmp-XXXXXX" beside it); returns how many. Only for a caller that knows no other
// writer of `path` is running (e.g. it holds a lock all writers take).
int remove_stale_temporaries(const std::string& path);

// True when both name the same file (existing files by identity, others by normalised path).
bool same_file(const std::string& a, const std::string& b);

// Throws std::invalid_argument when `output` is one of `inputs`, unless `force` is set.
void refuse_overwriting_input(const std::string& output, const std::vector<std::string>& inputs,
                              bool force);

}  // namespace motionopt
