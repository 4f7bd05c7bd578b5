// core: thread-count resolution, the usage-error types and cancellation.
#include <gtest/gtest.h>

#include <string>

#include "core/cancel.h"
#include "core/error.h"
#include "core/threads.h"
#include "core/units.h"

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
TEST(LengthUnits, NamesAndSizesInMetres) {
  ASSERT_FALSE(lengthUnits().empty());
  EXPECT_EQ(lengthUnits()[0].name, "m") << "metres first: the unit a scene without one is assumed in";
  EXPECT_EQ(lengthUnitFromName("mm")->metres, 0.001);
  EXPECT_EQ(lengthUnitFromName("cm")->metres, 0.01);
  EXPECT_EQ(lengthUnitFromName("in")->metres, 0.0254);  // the international inch, exactly
  EXPECT_DOUBLE_EQ(lengthUnitFromName("ft")->metres, 12 * 0.0254);
  EXPECT_FALSE(lengthUnitFromName("MM").has_value()) << "names are case-sensitive";
  EXPECT_FALSE(lengthUnitFromName("").has_value());
  for (const LengthUnit& u : lengthUnits()) EXPECT_EQ(lengthUnitFromName(u.name)->metres, u.metres) << u.name;
}

}  // namespace radmesh
