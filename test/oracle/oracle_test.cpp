// Tests of the refinement oracles: hand-computed values, invariants of eq. 15 (non-negativity,
// linearity, bias), the decision table, and the shared-edge behaviour DESIGN.md predicts.
#include "oracle/oracle.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/vec.h"
#include "formfactor/formfactor.h"

namespace radmesh {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

OracleQuery makeQuery(std::span<const double> kernel, double receiverArea = 2, double sourceArea = 3, double reflectance = 0.5,
                      double radiosity = 4) {
  OracleQuery q;
  q.receiverArea = receiverArea;
  q.sourceArea = sourceArea;
  q.receiverReflectance = reflectance;
  q.sourceRadiosity = radiosity;
  q.kernel = kernel;
  return q;
}

// Eq. 15's bracket evaluated literally, in long double, as an independent reference.
double literalJensenGap(std::span<const double> kernel) {
  long double sum = 0, sumGLogG = 0;
  for (double g : kernel) {
    sum += g;
    if (g > 0) sumGLogG += g * std::log2(static_cast<long double>(g));
  }
  const long double n = kernel.size();
  const long double mean = sum / n;
  const long double meanLogMean = mean > 0 ? mean * std::log2(mean) : 0;
  return static_cast<double>(sumGLogG / n - meanLogMean);
}

// ---------------------------------------------------------------------------- Jensen gap

TEST(JensenGap, HandComputedTwoSampleKernels) {
  // {1, 3}: ½(1·0 + 3 log2 3) − 2 log2 2 = 1.5 log2 3 − 2.
  const std::array<double, 2> a{1, 3};
  EXPECT_NEAR(jensenGapLog2(a), 1.5 * std::log2(3.0) - 2, 4 * kEps);
  // {0, 4}: ½(0·log 0 + 4·2) − 2·1 = 2, using 0·log 0 = 0.
  const std::array<double, 2> b{0, 4};
  EXPECT_NEAR(jensenGapLog2(b), 2.0, 4 * kEps);
  // {a, b} in general: ½(a log2 a + b log2 b) − m log2 m, m = (a+b)/2.
  const std::array<double, 2> c{0.2, 7.5};
  const double m = 3.85;
  EXPECT_NEAR(jensenGapLog2(c), 0.5 * (0.2 * std::log2(0.2) + 7.5 * std::log2(7.5)) - m * std::log2(m),
              16 * kEps * m * std::log2(m));
}

TEST(JensenGap, ExactlyZeroForConstantOccludedOrEmptyKernels) {
  const std::vector<double> constant(10, 0.1);  // Ḡ rounds to 0.09999999999999999
  EXPECT_EQ(jensenGapLog2(constant), 0.0);
  const std::vector<double> occluded(10, 0.0);
  EXPECT_EQ(jensenGapLog2(occluded), 0.0);
  EXPECT_EQ(jensenGapLog2({}), 0.0);
  const std::array<double, 1> single{3.7};
  EXPECT_EQ(jensenGapLog2(single), 0.0);
  EXPECT_EQ(MiOracle{}.error(makeQuery(constant)), 0.0);
  EXPECT_EQ(MiOracle{}.error(makeQuery(occluded)), 0.0);
}

TEST(JensenGap, InvalidSamplesCountAsOccluded) {
  // Precondition G ≥ 0 finite; violations behave like G = 0 instead of producing NaN.
  const std::array<double, 2> reference{0, 4};
  const double expected = jensenGapLog2(reference);
  for (double bad :
       {-1.0, -0.0, std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    const std::array<double, 2> kernel{bad, 4};
    EXPECT_EQ(jensenGapLog2(kernel), expected) << bad;
    EXPECT_TRUE(std::isfinite(SmoothOracle{}.error(makeQuery(kernel)))) << bad;
  }
}

// Random kernels of many shapes: wide dynamic range, zeros (partial occlusion), and nearly
// constant ones where the literal formula cancels badly.
std::vector<double> randomKernel(RandomStream& random) {
  const int n = 1 + static_cast<int>(random.uniform() * 20);
  const int kind = static_cast<int>(random.uniform() * 4);
  std::vector<double> kernel(n);
  for (double& g : kernel) {
    switch (kind) {
      case 0:
        g = random.uniform();
        break;
      case 1:
        g = std::exp(60 * random.uniform() - 30);
        break;
      case 2:
        g = random.uniform() < 0.4 ? 0.0 : 5 * random.uniform();
        break;
      default:
        g = 2.5 * (1 + 1e-9 * random.uniform());
        break;
    }
  }
  return kernel;
}

TEST(JensenGap, NeverNegativeAndAgreesWithTheLiteralFormula) {
  RandomStream random(11, 0);
  for (int trial = 0; trial < 20000; ++trial) {
    const std::vector<double> kernel = randomKernel(random);
    const double gap = jensenGapLog2(kernel);
    ASSERT_GE(gap, 0.0) << "trial " << trial;
    ASSERT_TRUE(std::isfinite(gap)) << "trial " << trial;
    // The literal bracket of eq. 15 loses about ε·N·Ḡ·(1 + |log2 Ḡ|) to cancellation (in
    // long double, ε ≈ 1.1e-19; our result carries ≈ ε_double·N·Ḡ): allow 1e-13 of that scale.
    double mean = 0;
    for (double g : kernel) mean += g;
    mean /= kernel.size();
    if (mean == 0) {  // fully occluded: both are exactly 0
      EXPECT_EQ(gap, 0.0);
      continue;
    }
    const double scale = mean * (1 + std::abs(std::log2(mean))) * kernel.size();
    EXPECT_NEAR(gap, literalJensenGap(kernel), 1e-14 * scale) << "trial " << trial;
  }
}

TEST(MiOracle, NeverNegative) {
  RandomStream random(12, 0);
  for (int trial = 0; trial < 20000; ++trial) {
    const std::vector<double> kernel = randomKernel(random);
    const OracleQuery q = makeQuery(kernel, random.uniform(), random.uniform(), random.uniform(), 10 * random.uniform());
    ASSERT_GE(MiOracle{}.error(q), 0.0) << "trial " << trial;
    ASSERT_GE(SmoothOracle{}.error(q), 0.0) << "trial " << trial;
  }
}

TEST(MiOracle, LinearInTheKernelScale) {
  // e(c·G) = c·e(G) analytically. Numerically r_k = G_k/Ḡ changes by at most ≈ (N + 2) ε
  // relative under scaling; each term t(r) = r ln r − r + 1 moves by |ln r|·r·δr, and for the
  // kernels used here (uniform on (0.05, 1), N = 10, gap/Ḡ ≳ 1e-2) that is below 1e-13 of the
  // gap; products by c add a few ε. So 1e-12 relative is generous but still ~1e4× tighter
  // than any real non-linearity (a log c term would be of relative size ~1).
  RandomStream random(13, 0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> kernel(10);
    for (double& g : kernel) g = 0.05 + 0.95 * random.uniform();
    const double base = MiOracle{}.error(makeQuery(kernel));
    ASSERT_GT(base, 0);
    for (double c : {1e-8, 0.37, 3.0, 123.456, 1e9}) {
      std::vector<double> scaled = kernel;
      for (double& g : scaled) g *= c;
      EXPECT_NEAR(MiOracle{}.error(makeQuery(scaled)), c * base, 1e-12 * c * base) << c;
    }
    // Scaling by a power of two is exact in binary floating point, so everything is.
    std::vector<double> doubled = kernel;
    for (double& g : doubled) g *= 1024;
    EXPECT_EQ(MiOracle{}.error(makeQuery(doubled)), 1024 * base);
  }
}

TEST(MiOracle, LinearInAreasReflectanceAndRadiosity) {
  const std::array<double, 4> kernel{0.1, 0.4, 0.0, 0.9};
  const double base = MiOracle{}.error(makeQuery(kernel, 2, 3, 0.5, 4));
  // The error is a product of five factors: scaling one by c changes the result by c up to
  // the rounding of the product (≤ 5 ε relative).
  for (double c : {0.3, 7.0}) {
    EXPECT_NEAR(MiOracle{}.error(makeQuery(kernel, 2 * c, 3, 0.5, 4)), c * base, 8 * kEps * c * base);
    EXPECT_NEAR(MiOracle{}.error(makeQuery(kernel, 2, 3 * c, 0.5, 4)), c * base, 8 * kEps * c * base);
    EXPECT_NEAR(MiOracle{}.error(makeQuery(kernel, 2, 3, 0.5 * c, 4)), c * base, 8 * kEps * c * base);
    EXPECT_NEAR(MiOracle{}.error(makeQuery(kernel, 2, 3, 0.5, 4 * c)), c * base, 8 * kEps * c * base);
  }
  EXPECT_NEAR(base, 2 * 3 * 0.5 * 4 * jensenGapLog2(kernel), 8 * kEps * base);
}

TEST(MiOracle, HandComputedValue) {
  // A_i ρ A_j B = 2·0.5·3·4 = 12; gap of {0, 4} is 2 → 24.
  const std::array<double, 2> kernel{0, 4};
  EXPECT_NEAR(MiOracle{}.error(makeQuery(kernel)), 24.0, 64 * kEps);
}

// Expected value of the N-sample gap (in bits) for G uniform on [0, 1], from the exact
// distribution of the sample mean: S = N·Ḡ has the Irwin–Hall density
//   f(s) = 1/(N−1)! Σ_k (−1)^k C(N,k) (s − k)_+^(N−1),
// and E[(1/N) Σ G log G] = E[G log G] = −1/4 nats. The integral over s is done by the midpoint
// rule on each unit interval (the integrand is smooth there and ~s^N ln s near 0), 20000
// cells each: error ≪ 1e-8, far below the Monte Carlo tolerance.
double exactExpectedGapUniform(int n) {
  auto density = [n](double s) {
    double f = 0, binomial = 1, factorial = 1;
    for (int i = 1; i < n; ++i) factorial *= i;
    for (int k = 0; k <= n; ++k) {
      if (k > 0) binomial = binomial * (n - k + 1) / k;
      if (s > k) f += (k % 2 ? -1 : 1) * binomial * std::pow(s - k, n - 1);
    }
    return f / factorial;
  };
  const int cells = 20000;
  double meanLogMean = 0;
  for (int a = 0; a < n; ++a) {
    for (int i = 0; i < cells; ++i) {
      const double s = a + (i + 0.5) / cells;
      const double mean = s / n;
      meanLogMean += mean * std::log(mean) * density(s) / cells;
    }
  }
  return (-0.25 - meanLogMean) / std::numbers::ln2;
}

TEST(JensenGap, SmallSampleBiasMatchesTheory) {
  // G ~ U[0,1]: the true (large-N) gap is E[G log2 G] − E[G] log2 E[G]
  //   = (−1/4 + ½ ln 2) / ln 2 ≈ 0.139328 bits.
  const double trueGap = (-0.25 + 0.5 * std::numbers::ln2) / std::numbers::ln2;
  // DESIGN.md: the N-sample gap is biased low, mean ≈ (N−1)/N of the true gap. That is the
  // second-order (delta-method) result: E[gap_N] = gap_∞ − σ²/(2μ ln 2)/N + O(1/N²), and
  // σ²/(2μ ln 2) equals gap_∞ only to second order. Here σ²/(2μ) = 1/12 nats while
  // gap_∞ = 0.0966 nats, so the ratio is (N−1)/N + R/(N·gap_∞) + O(1/N²) with
  // R = gap_∞ − 1/(12 ln 2) (≈ 0.137·gap_∞/N: 3.4% at N = 4, 1.4% at N = 10).
  const double residual = trueGap - 1 / (12 * std::numbers::ln2);
  for (int n : {2, 4, 10}) {
    const int draws = 100000;
    RandomStream random(99, static_cast<std::uint64_t>(n));
    double sum = 0, sumSquares = 0;
    std::array<double, 10> kernel{};
    for (int d = 0; d < draws; ++d) {
      for (int k = 0; k < n; ++k) kernel[k] = random.uniform();
      const double gap = jensenGapLog2(std::span<const double>(kernel.data(), n));
      sum += gap;
      sumSquares += gap * gap;
    }
    const double mean = sum / draws;
    const double standardError = std::sqrt((sumSquares / draws - mean * mean) / (draws - 1));
    // Strict check: the Monte Carlo mean is within 5 standard errors of the exact expectation.
    const double exact = exactExpectedGapUniform(n);
    EXPECT_NEAR(mean, exact, 5 * standardError) << "N=" << n;
    // DESIGN's approximation, with the first-order residual as the allowed deviation.
    const double ratio = mean / trueGap;
    const double expectedRatio = (n - 1.0) / n;
    EXPECT_NEAR(ratio, expectedRatio, residual / (n * trueGap) + 5 * standardError / trueGap) << "N=" << n;
    EXPECT_LT(ratio, 1.0) << "biased low";
  }
}

// ---------------------------------------------------------------------------- smooth, power

TEST(SmoothOracle, HandComputedValues) {
  // Eq. 2 is a radiosity: no A_i. {1, 2, 6}: Ḡ = 3, max − Ḡ = 3, Ḡ − min = 2 → 3;
  // × ρ A_j B = 0.5·3·4 = 6 → 18.
  const std::array<double, 3> a{1, 2, 6};
  EXPECT_NEAR(SmoothOracle{}.error(makeQuery(a)), 18.0, 64 * kEps);
  // {1, 5, 6}: Ḡ = 4, max − Ḡ = 2, Ḡ − min = 3 → 3 (the other branch of the max) → 18.
  const std::array<double, 3> b{1, 5, 6};
  EXPECT_NEAR(SmoothOracle{}.error(makeQuery(b)), 18.0, 64 * kEps);
  // {0, 0, 0, 8}: Ḡ = 2, max − Ḡ = 6 → 6·6 = 36.
  const std::array<double, 4> c{0, 0, 0, 8};
  EXPECT_NEAR(SmoothOracle{}.error(makeQuery(c)), 36.0, 64 * kEps);
}

TEST(SmoothOracle, ZeroForConstantOrEmptyKernel) {
  const std::vector<double> constant(7, 0.1);
  EXPECT_EQ(SmoothOracle{}.error(makeQuery(constant)), 0.0);
  const std::vector<double> occluded(7, 0.0);
  EXPECT_EQ(SmoothOracle{}.error(makeQuery(occluded)), 0.0);
  EXPECT_EQ(SmoothOracle{}.error(makeQuery({})), 0.0);
}

TEST(PowerOracle, HandComputedValue) {
  // ρ A_i F̃ B = 0.5 · 2 · 0.25 · 8 = 2; the kernel is ignored.
  OracleQuery q = makeQuery({}, 2, 3, 0.5, 8);
  q.unoccludedFormFactor = 0.25;
  EXPECT_EQ(PowerOracle{}.error(q), 2.0);
  const std::array<double, 2> kernel{0, 100};
  q.kernel = kernel;
  EXPECT_EQ(PowerOracle{}.error(q), 2.0);
  EXPECT_FALSE(PowerOracle::needsKernelSamples);
  EXPECT_TRUE(SmoothOracle::needsKernelSamples);
  EXPECT_TRUE(MiOracle::needsKernelSamples);
}

// ---------------------------------------------------------------------------- names

TEST(OracleNames, RoundTrip) {
  ASSERT_EQ(oracleNames().size(), 4u);
  for (std::string_view name : oracleNames()) {
    const std::optional<Oracle> oracle = oracleFromName(name);
    ASSERT_TRUE(oracle) << name;
    EXPECT_EQ(oracleName(*oracle), name);
  }
  EXPECT_TRUE(std::holds_alternative<MiOracle>(*oracleFromName("mi")));
  EXPECT_TRUE(std::holds_alternative<SmoothOracle>(*oracleFromName("smooth")));
  EXPECT_TRUE(std::holds_alternative<PowerOracle>(*oracleFromName("power")));
  EXPECT_TRUE(std::holds_alternative<UniformOracle>(*oracleFromName("uniform")));
}

TEST(UniformOracle, ErrorIsTheLargerAreaWhateverTheLighting) {
  // The baseline ignores the light: only the areas decide, so the larger element is split
  // until both are at most the threshold (ε · scene area in the solvers).
  OracleQuery q;
  q.receiverArea = 2;
  q.sourceArea = 3;
  q.receiverReflectance = 0.5;
  q.sourceRadiosity = 0;  // nothing to propagate: power and mi would accept
  EXPECT_EQ(UniformOracle{}.error(q), 3.0);
  q.sourceRadiosity = 7;
  q.unoccludedFormFactor = 0.25;
  EXPECT_EQ(UniformOracle{}.error(q), 3.0);
  EXPECT_FALSE(UniformOracle::needsKernelSamples);
  EXPECT_EQ(UniformOracle::errorUnit, ErrorUnit::Area);
  EXPECT_EQ(decideRefinement(UniformOracle{}.error(q), 2.5, q.receiverArea, q.sourceArea, {}), Refinement::SplitSource);
  EXPECT_EQ(decideRefinement(UniformOracle{}.error(q), 3.0, q.receiverArea, q.sourceArea, {}), Refinement::Accept);
}

TEST(OracleNames, InvalidNameIsEmpty) {
  for (std::string_view bad : {"MI", "", "entropy", "mi "}) EXPECT_FALSE(oracleFromName(bad)) << "accepted '" << bad << "'";
}

TEST(OracleNames, DefaultEpsilonIsTheMember) {
  EXPECT_EQ(defaultEpsilon(PowerOracle{}), PowerOracle::defaultEpsilon);
  EXPECT_EQ(defaultEpsilon(SmoothOracle{}), SmoothOracle::defaultEpsilon);
  EXPECT_EQ(defaultEpsilon(MiOracle{}), MiOracle::defaultEpsilon);
  // The three scales differ: power 5e-4 (RenderPark's default), smooth 1e-3, mi 1e-4.
  EXPECT_LT(MiOracle::defaultEpsilon, PowerOracle::defaultEpsilon);
  EXPECT_LT(PowerOracle::defaultEpsilon, SmoothOracle::defaultEpsilon);
}

// ---------------------------------------------------------------------------- decisions

TEST(DecideRefinement, DecisionTable) {
  using R = Refinement;
  struct Row {
    double error, threshold, receiverArea, sourceArea;
    bool receiverSplittable, sourceSplittable;
    Refinement expected;
  };
  const Row table[] = {
      // Below or at the threshold: accept whatever the limits.
      {0.5, 1.0, 2, 1, true, true, R::Accept},
      {1.0, 1.0, 2, 1, true, true, R::Accept},  // "refine when error > threshold"
      {0.0, 0.0, 2, 1, true, true, R::Accept},
      {std::nan(""), 1.0, 2, 1, true, true, R::Accept},
      // Above: the larger element splits when it may.
      {2.0, 1.0, 2, 1, true, true, R::SplitReceiver},
      {2.0, 1.0, 1, 2, true, true, R::SplitSource},
      // Larger one at its limit: the other one splits.
      {2.0, 1.0, 2, 1, false, true, R::SplitSource},
      {2.0, 1.0, 1, 2, true, false, R::SplitReceiver},
      // Smaller one at its limit does not matter.
      {2.0, 1.0, 2, 1, true, false, R::SplitReceiver},
      {2.0, 1.0, 1, 2, false, true, R::SplitSource},
      // Neither may split: accept.
      {2.0, 1.0, 2, 1, false, false, R::Accept},
      {2.0, 1.0, 1, 2, false, false, R::Accept},
      // Ties split the receiver, then fall back to the source.
      {2.0, 1.0, 1, 1, true, true, R::SplitReceiver},
      {2.0, 1.0, 1, 1, false, true, R::SplitSource},
      {2.0, 1.0, 1, 1, false, false, R::Accept},
      // Infinite error still refines.
      {std::numeric_limits<double>::infinity(), 1.0, 1, 3, true, true, R::SplitSource},
  };
  for (std::size_t k = 0; k < std::size(table); ++k) {
    const Row& row = table[k];
    const SplitLimits limits{row.receiverSplittable, row.sourceSplittable};
    EXPECT_EQ(decideRefinement(row.error, row.threshold, row.receiverArea, row.sourceArea, limits), row.expected) << "row " << k;
  }
}

// ---------------------------------------------------------------------------- behaviour

// Radical inverse in base b: a fixed low-discrepancy coordinate in (0, 1) for index k ≥ 1.
double radicalInverse(int k, int base) {
  double inverse = 0, digit = 1.0 / base;
  for (; k > 0; k /= base, digit /= base) inverse += (k % base) * digit;
  return inverse;
}

// Kernel samples for a receiver s×s on the floor (z = 0, normal +z, y ∈ [0, s]) and a source
// s×s on the wall (y = 0, normal +y, z ∈ [0, s]), sharing the edge x ∈ [0, s] on the x axis.
// The N point pairs are fixed stratified points in each element's (u, v) square (Hammersley
// in base 2 and 3), so every level uses the same relative positions.
std::vector<double> sharedEdgeKernel(double s, int n) {
  std::vector<double> kernel;
  for (int k = 0; k < n; ++k) {
    const Vec3 x(s * (k + 0.5) / n, s * radicalInverse(k + 1, 2), 0);
    const Vec3 y(s * radicalInverse(k + 1, 3), 0, s * (n - k - 0.5) / n);
    kernel.push_back(pointKernel(x, {0, 0, 1}, y, {0, 1, 0}));
  }
  return kernel;
}

TEST(Behaviour, SharedEdgeMiFallsFourfoldPerLevelClassicRadiosityDoesNot) {
  // DESIGN.md: along a shared edge F ∝ 1/s² per unit area (G scales as 1/s²) while A ∝ s², so
  // the classic estimate of eq. 2 — a radiosity, ρ·ΔG·A_j·B_j — stays constant as both elements
  // halve, whereas eq. 15 carries A_i·A_j and falls 4× per level. The geometry is
  // self-similar and the sample points are fixed relative to the elements, and s = 2^−l scales
  // every coordinate exactly in binary floating point, so G_k(s/2) = 4·G_k(s) bit for bit: the
  // ratios are 4 and 1 up to the rounding of the final products (a few ε). The brief's looser
  // bands ([3, 5] for MI, < 2.5 for classic) are asserted, plus the exact values.
  const int n = 10;
  const double reflectance = 0.5, radiosity = 1;
  double previousMi = 0, previousClassic = 0;
  for (int level = 0; level < 3; ++level) {
    const double s = std::ldexp(1.0, -level);
    const std::vector<double> kernel = sharedEdgeKernel(s, n);
    const OracleQuery q = makeQuery(kernel, s * s, s * s, reflectance, radiosity);
    const double mi = MiOracle{}.error(q);
    const double classicRadiosity = SmoothOracle{}.error(q);  // eq. 2, a radiosity
    ASSERT_GT(mi, 0);
    ASSERT_GT(classicRadiosity, 0);
    if (level > 0) {
      const double miRatio = previousMi / mi;
      const double classicRatio = previousClassic / classicRadiosity;
      EXPECT_GE(miRatio, 3.0);
      EXPECT_LE(miRatio, 5.0);
      EXPECT_LT(classicRatio, 2.5);
      EXPECT_NEAR(miRatio, 4.0, 1e-13);
      EXPECT_NEAR(classicRatio, 1.0, 1e-13);
    }
    previousMi = mi;
    previousClassic = classicRadiosity;
  }
}

TEST(Behaviour, PowerOracleIgnoresSmoothnessOfAFlatKernel) {
  // Two 0.1×0.1 squares facing each other at distance 1: the kernel varies by O((a/d)²) ≈ 1%
  // over the pair, so the Jensen gap is O(1e-4)·Ḡ (second order in the variation), while the
  // power oracle's F̃ ≈ A_j·Ḡ carries no such factor: e_mi/e_power = gap/Ḡ ≲ 1e-3.
  const double a = 0.1;
  std::vector<double> kernel;
  for (int k = 0; k < 10; ++k) {
    const Vec3 x(a * (k + 0.5) / 10, a * radicalInverse(k + 1, 2), 0);
    const Vec3 y(a * radicalInverse(k + 1, 3), a * (9.5 - k) / 10, 1);
    kernel.push_back(pointKernel(x, {0, 0, 1}, y, {0, 0, -1}));
  }
  OracleQuery q = makeQuery(kernel, a * a, a * a, 0.5, 10);
  const std::array<Vec3, 4> source = {Vec3(0, 0, 1), Vec3(0, a, 1), Vec3(a, a, 1), Vec3(a, 0, 1)};
  q.unoccludedFormFactor = pointToPolygonFormFactor({a / 2, a / 2, 0}, {0, 0, 1}, source);
  const double power = PowerOracle{}.error(q);
  const double mi = MiOracle{}.error(q);
  ASSERT_GT(power, 0);
  EXPECT_LT(mi, 1e-3 * power);
}

}  // namespace
}  // namespace radmesh
