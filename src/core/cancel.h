// Cooperative cancellation: a caller asks a long computation to stop; the computation checks
// between units of work (iterations, passes, scenes) and throws Cancelled.
#pragma once

#include <atomic>
#include <stdexcept>

namespace radmesh {

/// Thrown by a computation that saw its CancelToken set. Not an error of the input: callers
/// that cancel catch it and report "interrupted".
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// A flag one thread sets (a signal handler's watcher, a batch driver) and workers poll.
/// Cheap to poll (one relaxed atomic load); never reset once set.
class CancelToken {
 public:
  /// Asks every computation holding this token to stop at its next check.
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  /// Throws Cancelled if cancel() was called.
  void check() const {
    if (cancelled()) throw Cancelled{};
  }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace radmesh
