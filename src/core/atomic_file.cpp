// AtomicFile: temporary file beside the target, renamed over it only after a clean close.
#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core/error.h"

namespace radmesh {
namespace {

// The temporary must live in the target's directory: rename(2) is atomic only within one
// file system. The name starts with '.' so directory listings and globs skip it, and carries
// the pid plus a per-process counter so concurrent writers (other processes, or several
// AtomicFiles in this one) never share a temporary. The counter is the only process-wide
// state in io; it affects names only, never results.
std::filesystem::path temporaryPathFor(const std::filesystem::path& target) {
  static std::atomic<unsigned long long> counter{0};
  // Built with append(): GCC 12 warns falsely (-Wrestrict) on `"." + std::string`.
  std::string name(".");
  name.append(target.filename().string())
      .append(".tmp-")
      .append(std::to_string(::getpid()))
      .append("-")
      .append(std::to_string(counter.fetch_add(1, std::memory_order_relaxed)));
  return target.parent_path() / name;
}

std::string reason(int error) { return error != 0 ? std::strerror(error) : "unknown I/O error"; }

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target, bool binary) : target_(std::move(target)) {
  if (target_.empty()) throw InputError("", 0, "output file name is empty");
  if (!target_.has_filename()) throw InputError(target_.string(), 0, "output path names a directory, not a file");
  // Check the directory first: the stream would only report "No such file or directory",
  // which does not say which part of the path is missing.
  const std::filesystem::path directory = target_.parent_path().empty() ? "." : target_.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) {
    throw InputError(target_.string(), 0, "cannot create output file: directory '" + directory.string() + "' does not exist");
  }
  if (std::filesystem::is_directory(target_, ec)) {
    throw InputError(target_.string(), 0, "cannot create output file: a directory of that name exists");
  }
  temporary_ = temporaryPathFor(target_);
  errno = 0;
  stream_.open(temporary_, binary ? std::ios::out | std::ios::trunc | std::ios::binary : std::ios::out | std::ios::trunc);
  if (!stream_.is_open()) {
    const int error = errno;
    throw InputError(target_.string(), 0,
                     "cannot create output file (temporary '" + temporary_.filename().string() + "'): " + reason(error));
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  // Not committed: an exception or early return. Discard everything, leave the target alone.
  stream_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::commit() {
  if (committed_) return;
  auto fail = [this](const std::string& what) {
    stream_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    committed_ = true;  // nothing left for the destructor to clean up
    throw std::runtime_error(target_.string() + ": " + what);
  };
  // errno is only meaningful if the failing call set it, hence the reset before each step.
  errno = 0;
  stream_.flush();
  if (!stream_) fail("writing failed: " + reason(errno));
  errno = 0;
  stream_.close();  // the final flush of the buffer happens here and can fail (ENOSPC, EIO)
  if (stream_.fail()) fail("closing failed: " + reason(errno));
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) fail("cannot move the finished file into place: " + ec.message());
  committed_ = true;
}

}  // namespace radmesh
