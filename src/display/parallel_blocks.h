// parallelBlocks: a cancellable parallel loop over blocks of an index range, for the gathers.
#pragma once

#include <atomic>
#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/cancel.h"

namespace radmesh {

/// Runs body(begin, end) over blocks of [0, count) of about `grain` indices, in parallel in
/// `arena`. Once `cancel` is set no further block starts, and Cancelled is thrown after the
/// running ones end; so a long gather stops within one block's work. `body` writes only its
/// own indices' results (the loop adds no synchronisation).
template <class Body>
void parallelBlocks(tbb::task_arena& arena, std::size_t count, std::size_t grain, const CancelToken* cancel, Body&& body) {
  std::atomic<bool> stop{false};
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain), [&](const tbb::blocked_range<std::size_t>& range) {
      if (stop.load(std::memory_order_relaxed)) return;
      if (cancel && cancel->cancelled()) {
        stop.store(true, std::memory_order_relaxed);
        return;
      }
      body(range.begin(), range.end());
    });
  });
  if (cancel) cancel->check();
}

}  // namespace radmesh
