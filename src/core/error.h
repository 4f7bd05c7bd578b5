// Error types: bad user input carries file:line; only main() turns errors into exit codes.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace radmesh {

/// Bad user input (scene file, option value). what() reads "file:line: message" when a line
/// is known, "file: message" otherwise, so the user can jump to the offending line.
class InputError : public std::runtime_error {
 public:
  /// line 0 means "no particular line" (e.g. a missing file or a scene-wide problem).
  InputError(std::string file, std::size_t line, const std::string& message)
      : std::runtime_error(format(file, line, message)), file_(std::move(file)), line_(line) {}

  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  static std::string format(const std::string& file, std::size_t line, const std::string& message) {
    if (file.empty()) return message;
    if (line == 0) return file + ": " + message;
    return file + ":" + std::to_string(line) + ": " + message;
  }
  std::string file_;
  std::size_t line_;
};

/// A usage error: a setting or argument the user gave is out of range or inconsistent, found
/// before any work starts. main() exits with 2 for it (InputError: 1).
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

/// A usage error about one setting, named by its settings-schema key (e.g. "min_area"), not by
/// a command-line flag: the library does not know where the value came from. what() reads
/// "<key> <problem>"; problem() is the part after the key, so a caller that knows the source
/// can name the setting as the user wrote it ("--min-area must be…", "'min_area' must be…").
class SettingError : public UsageError {
 public:
  SettingError(std::string key, std::string problem)
      : UsageError(key + " " + problem), key_(std::move(key)), problem_(std::move(problem)) {}

  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string key_;
  std::string problem_;
};

}  // namespace radmesh
