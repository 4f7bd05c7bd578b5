// Tests of parallelBlocks: every index once, and a set cancel token stops the loop with Cancelled.
#include "display/parallel_blocks.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace radmesh {
namespace {

TEST(ParallelBlocks, VisitsEveryIndexExactlyOnce) {
  tbb::task_arena arena(2);
  std::vector<std::atomic<int>> visits(1001);
  CancelToken cancel;  // never set
  parallelBlocks(arena, visits.size(), 16, &cancel, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) ++visits[i];
  });
  for (std::size_t i = 0; i < visits.size(); ++i) EXPECT_EQ(visits[i].load(), 1) << i;
}

TEST(ParallelBlocks, ACancelledLoopStartsNoBlockAndThrows) {
  tbb::task_arena arena(2);
  CancelToken cancel;
  cancel.cancel();
  std::atomic<int> blocks{0};
  EXPECT_THROW(parallelBlocks(arena, 1000, 16, &cancel, [&](std::size_t, std::size_t) { ++blocks; }), Cancelled);
  EXPECT_EQ(blocks.load(), 0);
}

TEST(ParallelBlocks, CancellingMidwayStopsStartingBlocks) {
  // One thread, so blocks run one after another: the block that sets the token is the last to
  // run, and the loop throws after it.
  tbb::task_arena arena(1);
  CancelToken cancel;
  std::atomic<int> blocks{0};
  EXPECT_THROW(parallelBlocks(arena, 1000, 10, &cancel,
                              [&](std::size_t, std::size_t) {
                                if (++blocks == 3) cancel.cancel();
                              }),
               Cancelled);
  EXPECT_EQ(blocks.load(), 3);
}

}  // namespace
}  // namespace radmesh
