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

}  // namespace radmesh
