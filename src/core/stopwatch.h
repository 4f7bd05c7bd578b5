// Wall-clock seconds for the stages' timings (steady_clock: never jumps with the system time).
#pragma once

#include <chrono>

namespace radmesh {

/// Seconds of steady_clock elapsed since t.
inline double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace radmesh
