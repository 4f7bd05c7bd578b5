// Console output of a single interactive run (see console.h).
#include "console.h"

#include <cstdio>
#include <string>

namespace radmesh::cli {

app::JobCallbacks consoleCallbacks(ProgressLine& progressLine) {
  app::JobCallbacks callbacks;
  callbacks.log = [&progressLine](const std::string& line) {
    progressLine.finish();
    std::fprintf(stderr, "radmesh: %s\n", line.c_str());
  };
  callbacks.progress = [&progressLine](int it, int planned, std::size_t leaves) {
    progressLine.update("  iteration " + std::to_string(it) + " (at most " + std::to_string(planned) +
                        "): " + std::to_string(leaves) + " leaves");
  };
  return callbacks;
}

}  // namespace radmesh::cli
