// AtomicFile: write to a temporary file beside the target and rename it into place on commit,
// so a failed or interrupted run never leaves a half-written output.
#pragma once

#include <filesystem>
#include <fstream>

namespace radmesh {

/// Usage: AtomicFile f(path); f.stream() << ...; f.commit();  Without commit() (an exception,
/// an early return) the temporary file is removed and the target is untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return stream_; }
  /// Flushes, checks for write errors, renames into place. Throws std::runtime_error naming
  /// the file on failure (and removes the temporary).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace radmesh
