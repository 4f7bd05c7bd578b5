// core: thread-count resolution, the usage-error types and cancellation.
#include <gtest/gtest.h>

#include <string>

#include "core/cancel.h"
#include "core/error.h"
#include "core/threads.h"

namespace radmesh {
namespace {

TEST(WorkerThreads, ZeroIsAllCoresAndRequestsAreBoundedByTheCores) {
  EXPECT_GE(coreCount(), 1);
  EXPECT_EQ(workerThreads(0), coreCount());
  EXPECT_EQ(workerThreads(-3), coreCount());
  EXPECT_EQ(workerThreads(1), 1);
  EXPECT_EQ(workerThreads(1 << 20), coreCount());
}

TEST(SettingError, NamesTheKeyAndKeepsTheProblemApart) {
  const SettingError e("min_area", "must be between 1e-8 and 1 (got 2)");
  EXPECT_EQ(std::string(e.what()), "min_area must be between 1e-8 and 1 (got 2)");
  EXPECT_EQ(e.key(), "min_area");
  EXPECT_EQ(e.problem(), "must be between 1e-8 and 1 (got 2)");
  const UsageError& usage = e;  // a usage error (exit 2), not an input error (exit 1)
  EXPECT_NE(std::string(usage.what()).find("min_area"), std::string::npos);
}

TEST(CancelToken, ChecksPassUntilCancelledThenThrow) {
  CancelToken token;
  EXPECT_FALSE(token.cancelled());
  EXPECT_NO_THROW(token.check());
  token.cancel();
  EXPECT_TRUE(token.cancelled());
  EXPECT_THROW(token.check(), Cancelled);
}

}  // namespace
}  // namespace radmesh
