// Worker threads: what a thread-count setting means, resolved in one place.
#pragma once

#include <algorithm>
#include <thread>

namespace radmesh {

/// The machine's cores (at least 1).
inline int coreCount() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

/// Threads actually used for a request: 0 (or less) means all cores, and more than the cores
/// are bounded to the cores (more would only add overhead; results never depend on it).
inline int workerThreads(int requested) { return requested <= 0 ? coreCount() : std::min(requested, coreCount()); }

}  // namespace radmesh
