// core: thread-count resolution, the usage-error types, cancellation and the Sobol points.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/cancel.h"
#include "core/error.h"
#include "core/sampling.h"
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

namespace radmesh {
namespace {

// The (0, 2)-sequence property sobol2D promises: for every k ≤ 10, every aligned block of 2^k
// points of one digital shift is a (0, k, 2)-net, i.e. for each split of k into a + (k − a)
// the 2^a × 2^(k−a) grid of dyadic boxes holds exactly one point per box. A wrong direction
// number or bit order leaves some box with two points at some k.
TEST(Sobol2D, EveryAlignedBlockIsANetUnderAnyShift) {
  for (const auto& [shift1, shift2] : {std::pair<std::uint32_t, std::uint32_t>{0u, 0u}, {0x9E3779B9u, 0x7F4A7C15u}}) {
    for (int k = 0; k <= 10; ++k) {
      const std::uint32_t n = 1u << k;
      for (std::uint32_t block = 0; block < 3; ++block) {
        for (int a = 0; a <= k; ++a) {
          std::vector<int> inBox(n, 0);
          for (std::uint32_t i = 0; i < n; ++i) {
            const auto [u, v] = sobol2D(block * n + i, shift1, shift2);
            ASSERT_GE(u, 0.0);
            ASSERT_LT(u, 1.0);
            ASSERT_GE(v, 0.0);
            ASSERT_LT(v, 1.0);
            const auto column = static_cast<std::uint32_t>(u * (1u << a));
            const auto row = static_cast<std::uint32_t>(v * (1u << (k - a)));
            ++inBox[(row << a) | column];
          }
          for (std::uint32_t box = 0; box < n; ++box)
            ASSERT_EQ(inBox[box], 1) << "k " << k << " a " << a << " block " << block << " box " << box;
        }
      }
    }
  }
}

}  // namespace
}  // namespace radmesh
