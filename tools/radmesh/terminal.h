// Terminal helpers: whether stderr is a terminal, and a progress line that redraws in place.
#pragma once

#include <string>

namespace radmesh::cli {

/// True when stderr is an interactive terminal.
bool stderrIsTerminal();

/// Writes progress to stderr: a redrawn line on a terminal, plain lines otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  ~ProgressLine();
  void update(const std::string& text);
  /// Ends the redrawn line so later output starts on a fresh line.
  void finish();

 private:
  bool enabled_;
  bool terminal_;
  bool open_ = false;
};

}  // namespace radmesh::cli
