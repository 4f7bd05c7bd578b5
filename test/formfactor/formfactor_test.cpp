// Tests of the form factor module against closed forms (FACTS.md), quadrature and Monte Carlo.
#include "formfactor/formfactor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/random.h"

namespace radmesh {
namespace {

constexpr double kPi = std::numbers::pi;

// FACTS.md tables are rounded to 6 decimals: a correct value is within half a unit of the
// last digit, 5e-7 (plus a hair for the double evaluation itself).
constexpr double kSixDecimals = 5e-7 + 1e-12;

// Axis-aligned unit-normal square corners [x0,x1]×[y0,y1] at height z, counter-clockwise seen
// from below (lit side facing −z), i.e. facing a receiver under it.
std::vector<Vec3> downFacingRectangle(double x0, double x1, double y0, double y1, double z) {
  return {{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}};
}

// ---------------------------------------------------------------------------- closed forms

TEST(ClosedForms, ParallelRectanglesReproduceFactsTable) {
  EXPECT_NEAR(parallelRectanglesFormFactor(1, 1, 1), 0.199825, kSixDecimals);
  EXPECT_NEAR(parallelRectanglesFormFactor(1, 2, 1), 0.285875, kSixDecimals);
  EXPECT_NEAR(parallelRectanglesFormFactor(10, 10, 1), 0.826995, kSixDecimals);
  // Only the ratios X = a/c, Y = b/c matter, and the formula is symmetric in a and b.
  EXPECT_NEAR(parallelRectanglesFormFactor(3, 6, 3), parallelRectanglesFormFactor(1, 2, 1), 1e-14);
  EXPECT_NEAR(parallelRectanglesFormFactor(2, 1, 1), parallelRectanglesFormFactor(1, 2, 1), 1e-14);
}

TEST(ClosedForms, PerpendicularRectanglesReproduceFactsTable) {
  EXPECT_NEAR(perpendicularRectanglesFormFactor(1, 1, 1), 0.200044, kSixDecimals);
  EXPECT_NEAR(perpendicularRectanglesFormFactor(1, 2, 1), 0.232853, kSixDecimals);
  EXPECT_NEAR(perpendicularRectanglesFormFactor(2, 1, 1), 0.116426, kSixDecimals);
  EXPECT_NEAR(perpendicularRectanglesFormFactor(5, 10, 5), perpendicularRectanglesFormFactor(1, 2, 1), 1e-14);
}

TEST(ClosedForms, PerpendicularRectanglesAreReciprocal) {
  // A_1 F_12 = A_2 F_21 with A_1 = w·l, A_2 = h·l; the identity is exact, so the only slack
  // is the rounding of a dozen elementary functions (≈ 1e-15 relative each).
  for (double w : {0.1, 0.5, 1.0, 2.0, 7.0}) {
    for (double h : {0.2, 1.0, 3.0, 11.0}) {
      const double l = 1.3;
      EXPECT_NEAR(w * perpendicularRectanglesFormFactor(w, h, l), h * perpendicularRectanglesFormFactor(h, w, l), 1e-13)
          << "w=" << w << " h=" << h;
    }
  }
}

TEST(ClosedForms, UnitCubeClosure) {
  // Closure inside a cube is an exact identity: opposite face + four adjacent faces = 1.
  const double closure = parallelRectanglesFormFactor(1, 1, 1) + 4 * perpendicularRectanglesFormFactor(1, 1, 1);
  EXPECT_NEAR(closure, 1.0, 1e-13);
  // Same for a 2×1×1 box seen from a 1×1 end: opposite 1×1 at distance 2, four 1×2 sides.
  const double boxClosure = parallelRectanglesFormFactor(1, 1, 2) + 4 * perpendicularRectanglesFormFactor(1, 2, 1);
  EXPECT_NEAR(boxClosure, 1.0, 1e-13);
}

TEST(ClosedForms, NonPositiveSizesGiveZero) {
  EXPECT_EQ(parallelRectanglesFormFactor(0, 1, 1), 0);
  EXPECT_EQ(parallelRectanglesFormFactor(1, 1, -1), 0);
  EXPECT_EQ(perpendicularRectanglesFormFactor(1, 0, 1), 0);
  EXPECT_EQ(perpendicularRectanglesFormFactor(1, 1, std::nan("")), 0);
}

// ---------------------------------------------------------------------------- kernel

TEST(PointKernel, HandComputedValue) {
  // Receiver at the origin facing +z, source at (0, 0, 2) facing −z: cos = cos = 1, r² = 4.
  const double g = pointKernel({0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, -1});
  EXPECT_NEAR(g, 1 / (4 * kPi), 1e-16);
  // Off axis: y = (1, 0, 1), r² = 2, cosθx = 1/√2, source tilted to face x exactly: cosθy = 1.
  const Vec3 ny = Vec3(-1, 0, -1).normalized();
  EXPECT_NEAR(pointKernel({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, ny), (1 / std::sqrt(2.0)) / (2 * kPi), 1e-16);
}

TEST(PointKernel, ZeroWhenEitherFacesAwayOrPointsCoincide) {
  const Vec3 x(0, 0, 0), y(0.3, -0.2, 1.5);
  const Vec3 up(0, 0, 1), down(0, 0, -1);
  EXPECT_GT(pointKernel(x, up, y, down), 0);
  EXPECT_EQ(pointKernel(x, down, y, down), 0);  // receiver faces away
  EXPECT_EQ(pointKernel(x, up, y, up), 0);      // source faces away
  EXPECT_EQ(pointKernel(x, down, y, up), 0);    // both
  // Grazing: the source lies in the receiver's tangent plane.
  EXPECT_EQ(pointKernel(x, up, {1, 0, 0}, {-1, 0, 0}), 0);
  EXPECT_EQ(pointKernel(x, up, x, down), 0);
}

TEST(PointKernel, SymmetricInItsArguments) {
  RandomStream random(7, 1);
  auto randomUnit = [&random] {
    const double z = 2 * random.uniform() - 1;
    const double phi = 2 * kPi * random.uniform();
    const double s = std::sqrt(1 - z * z);
    return Vec3(s * std::cos(phi), s * std::sin(phi), z);
  };
  int nonZero = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 x(random.uniform(), random.uniform(), random.uniform());
    const Vec3 y(random.uniform(), random.uniform(), random.uniform());
    const Vec3 nx = randomUnit(), ny = randomUnit();
    const double gxy = pointKernel(x, nx, y, ny);
    const double gyx = pointKernel(y, ny, x, nx);
    // Swapping only reorders the same two products: equal to a few ulps.
    EXPECT_NEAR(gxy, gyx, 1e-14 * gxy);
    nonZero += gxy > 0;
  }
  // About a quarter of random orientation pairs face each other; make sure we tested those.
  EXPECT_GT(nonZero, 150);
}

// ---------------------------------------------------------------------------- Lambert

TEST(PointToPolygon, CentreOfUnitSquareAtHeightOne) {
  const auto square = downFacingRectangle(-0.5, 0.5, -0.5, 0.5, 1);
  EXPECT_NEAR(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, square), 0.2394565, 5e-8);
  // Independent closed form: four differential-to-corner-rectangle terms (a = b = ½, c = 1),
  // F = (1/2π)[A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))], A = B = ½.
  const double A = 0.5;
  const double corner = 2 * A / std::sqrt(1 + A * A) * std::atan(A / std::sqrt(1 + A * A)) / (2 * kPi);
  EXPECT_NEAR(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, square), 4 * corner, 1e-14);
}

TEST(PointToPolygon, OneSidedLikeTheKernel) {
  auto square = downFacingRectangle(-0.5, 0.5, -0.5, 0.5, 1);
  std::vector<Vec3> reversed(square.rbegin(), square.rend());  // lit side now faces +z, away
  EXPECT_EQ(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, reversed), 0);
  // Starting the same winding at a different corner changes nothing.
  std::vector<Vec3> rotated = {square[2], square[3], square[0], square[1]};
  EXPECT_NEAR(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, rotated), pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, square),
              1e-15);
}

TEST(PointToPolygon, OnAxisDiscAsRegular256Gon) {
  // Regular n-gon inscribed in the circle of radius R, at height h above x, facing x.
  // Error bound: the polygon misses the region between it and the circle, which has area
  // πR² − (n/2)R² sin(2π/n) and lies at radius ρ ≥ R cos(π/n) from the axis. On axis the
  // integrand of the form factor is cosθx cosθy/(π r²) = h²/(π(ρ²+h²)²), decreasing in ρ, so
  //   0 ≤ F_disc − F_polygon ≤ (πR² − A_n) · h² / (π (R² cos²(π/n) + h²)²).
  const int n = 256;
  for (const auto& [R, h] : {std::pair{1.0, 1.0}, {0.3, 2.0}, {5.0, 0.5}}) {
    std::vector<Vec3> polygon;
    for (int k = 0; k < n; ++k) {
      const double phi = -2 * kPi * k / n;  // clockwise from above = counter-clockwise from x
      polygon.emplace_back(R * std::cos(phi), R * std::sin(phi), h);
    }
    const double fDisc = R * R / (R * R + h * h);
    const double polygonArea = 0.5 * n * R * R * std::sin(2 * kPi / n);
    const double rInner = R * std::cos(kPi / n);
    const double bound = (kPi * R * R - polygonArea) * h * h / (kPi * (rInner * rInner + h * h) * (rInner * rInner + h * h));
    const double f = pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, polygon);
    // 256 edge terms each rounded to ~1e-16: 1e-13 of slack for arithmetic.
    EXPECT_LE(f, fDisc + 1e-13) << "R=" << R << " h=" << h;
    EXPECT_GE(f, fDisc - bound - 1e-13) << "R=" << R << " h=" << h;
    EXPECT_LT(bound, 1e-3 * fDisc);  // the bound is tight enough to mean something
  }
}

TEST(PointToPolygon, EntirelyBehindTangentPlaneGivesZero) {
  // Polygon below x's tangent plane, facing x (lit side up towards x).
  const std::vector<Vec3> below = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}};
  EXPECT_EQ(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, below), 0);
  // Touching the tangent plane along one edge but otherwise below: still nothing visible.
  const std::vector<Vec3> touching = {{2, -1, 0}, {2, 1, 0}, {2, 1, -1}, {2, -1, -1}};
  EXPECT_EQ(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, touching), 0);
}

// Midpoint-rule integral of pointKernel over a planar parallelogram corner + s·e1 + t·e2,
// s, t ∈ [0,1], with m×m cells: the form factor from the differential area at x to it.
double kernelQuadrature(const Vec3& x, const Vec3& n, const Vec3& corner, const Vec3& e1, const Vec3& e2, int m) {
  const Vec3 normal = e1.cross(e2);
  const double cellArea = normal.norm() / (m * m);
  const Vec3 ny = normal.normalized();
  double sum = 0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const Vec3 y = corner + (i + 0.5) / m * e1 + (j + 0.5) / m * e2;
      sum += pointKernel(x, n, y, ny);
    }
  }
  return sum * cellArea;
}

TEST(PointToPolygon, StraddlingPolygonEqualsItsClippedPart) {
  // x at the origin facing +z; a 2×2 wall in the plane X = 1 facing −X, spanning z ∈ [−1, 1]:
  // half of it is behind x's tangent plane.
  const Vec3 x(0, 0, 0), n(0, 0, 1);
  const std::vector<Vec3> wall = {{1, -1, -1}, {1, -1, 1}, {1, 1, 1}, {1, 1, -1}};
  const std::vector<Vec3> upperHalf = {{1, -1, 0}, {1, -1, 1}, {1, 1, 1}, {1, 1, 0}};
  const double fWall = pointToPolygonFormFactor(x, n, wall);
  const double fUpper = pointToPolygonFormFactor(x, n, upperHalf);
  EXPECT_GT(fUpper, 0.01);
  // The clip point sits 1e-12·extent above the plane: the sliver it drops has form factor
  // ≲ 1e-12, far below this tolerance.
  EXPECT_NEAR(fWall, fUpper, 1e-10);

  // A tilted parallelogram that crosses the plane obliquely, checked against quadrature of
  // the kernel over the whole parallelogram (the kernel is 0 below the plane by itself).
  const Vec3 corner(1, -0.5, -0.4), e1(0.3, 0, 1.2), e2(0, 1, 0.2);
  // Corners counter-clockwise around e1×e2, which must point towards x (lit side facing x).
  const std::vector<Vec3> parallelogram = {corner, corner + e1, corner + e1 + e2, corner + e2};
  ASSERT_GT(e1.cross(e2).dot(x - corner), 0);
  const double fLambert = pointToPolygonFormFactor(x, n, parallelogram);
  // The integrand is smooth except for a kink along the clip line (cosθx → 0 linearly), so
  // the midpoint rule converges like h²; m = 200 → 400 divides the error by ≈ 4, and the
  // fine result is within the coarse-to-fine difference of the truth (factor 1 instead of
  // the leading-order 1/3, as slack for the kink's irregular cell-by-cell behaviour).
  const double fCoarse = kernelQuadrature(x, n, corner, e1, e2, 200);
  const double fFine = kernelQuadrature(x, n, corner, e1, e2, 400);
  EXPECT_GT(fLambert, 0.01);
  EXPECT_NEAR(fLambert, fFine, std::abs(fCoarse - fFine) + 1e-12);
  EXPECT_LT(std::abs(fCoarse - fFine), 1e-4);  // the comparison is sharp
}

// Form factor from element i to element j by the midpoint rule over i's area of Lambert's
// point-to-polygon form factor: F_ij = (1/A_i) ∫_i F(x → j) dA_x. Receiver is the unit
// square [0,1]² (times the given sizes) at z = 0 facing +z.
double areaIntegral(double w, double l, const Vec3& nx, std::span<const Vec3> source, int m, bool receiverInXZ) {
  double sum = 0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const double u = (i + 0.5) / m * w;
      const double v = (j + 0.5) / m * l;
      const Vec3 x = receiverInXZ ? Vec3(v, 0, u) : Vec3(u, v, 0);
      sum += pointToPolygonFormFactor(x, nx, source);
    }
  }
  return sum / (m * m);
}

TEST(PointToPolygon, AreaIntegralReproducesParallelClosedForm) {
  // Unit squares at distance 1 (X = Y = 1) and 1×2 rectangles (X = 1, Y = 2).
  for (const auto& [a, b] : {std::pair{1.0, 1.0}, {1.0, 2.0}}) {
    const auto source = downFacingRectangle(0, a, 0, b, 1);
    const double exact = parallelRectanglesFormFactor(a, b, 1);
    // The integrand F(x → j) is smooth (analytic) on the receiver, so the midpoint rule has
    // error C h² + O(h⁴): from m = 16 to 32 the error drops 4×, hence
    // F_32 − F = (F_16 − F_32)/3 to leading order. Allow a factor 1.5 on that estimate for
    // the higher-order terms, and check the estimate's sign structure via Richardson.
    const double f16 = areaIntegral(a, b, {0, 0, 1}, source, 16, false);
    const double f32 = areaIntegral(a, b, {0, 0, 1}, source, 32, false);
    const double predictedError = std::abs(f16 - f32) / 3;
    EXPECT_NEAR(f32, exact, 1.5 * predictedError + 1e-13) << a << "x" << b;
    // Richardson extrapolation removes the h² term: what is left is O(h⁴), far smaller.
    const double richardson = (4 * f32 - f16) / 3;
    EXPECT_NEAR(richardson, exact, 0.05 * predictedError + 1e-13) << a << "x" << b;
  }
}

TEST(PointToPolygon, AreaIntegralReproducesPerpendicularClosedForm) {
  // Receiver w×l in the plane y = 0 facing +y (x from 0 to l, z from 0 to w), source h×l on
  // the floor z = 0 facing +z, sharing the edge along x. F(x → j) is bounded (→ ½ at the
  // shared edge) with a derivative that is only logarithmically singular there; that touches
  // one row of cells, so the midpoint rule keeps its h² order and the same Richardson
  // estimate of the fine error, with 1.5× slack, bounds it.
  const double w = 1, h = 2, l = 1;
  const std::vector<Vec3> floor = {{0, 0, 0}, {l, 0, 0}, {l, h, 0}, {0, h, 0}};
  const double exact = perpendicularRectanglesFormFactor(w, h, l);
  const double f32 = areaIntegral(w, l, {0, 1, 0}, floor, 32, true);
  const double f64 = areaIntegral(w, l, {0, 1, 0}, floor, 64, true);
  EXPECT_NEAR(f64, exact, 1.5 * std::abs(f32 - f64) / 3 + 1e-12);
  EXPECT_LT(std::abs(f64 - exact), std::abs(f32 - exact));
}

TEST(PointKernel, MonteCarloOverTwoSquaresReproducesClosedForm) {
  // F_ij = A_j · E[G(x, y)] with x uniform on i and y uniform on j. For parallel rectangles at
  // distance 1 the kernel is bounded (≤ 1/π), so the estimator has finite variance and the
  // sample mean is within 5 standard errors (estimated from the sample variance) of the truth
  // except with probability ≈ 6e-7 — and the seed is fixed, so the test is deterministic.
  for (const auto& [a, b] : {std::pair{1.0, 1.0}, {1.0, 2.0}}) {
    const int samples = 200000;
    RandomStream random(2024, static_cast<std::uint64_t>(a * 10 + b));
    double sum = 0, sumSquares = 0;
    for (int k = 0; k < samples; ++k) {
      const Vec3 x(a * random.uniform(), b * random.uniform(), 0);
      const Vec3 y(a * random.uniform(), b * random.uniform(), 1);
      const double estimate = a * b * pointKernel(x, {0, 0, 1}, y, {0, 0, -1});
      sum += estimate;
      sumSquares += estimate * estimate;
    }
    const double mean = sum / samples;
    const double variance = (sumSquares - samples * mean * mean) / (samples - 1);
    const double standardError = std::sqrt(variance / samples);
    EXPECT_NEAR(mean, parallelRectanglesFormFactor(a, b, 1), 5 * standardError) << a << "x" << b;
    EXPECT_LT(standardError, 1e-3);  // and the test is sharp enough to catch a real error
  }
}

// ---------------------------------------------------------------------------- disc estimate

TEST(DiscEstimate, ExactOnAxisForADisc) {
  // On axis, A/(π d² + A) with A = πR² is R²/(d² + R²): the exact disc form factor.
  for (const auto& [R, h] : {std::pair{1.0, 1.0}, {0.5, 3.0}, {2.0, 0.1}}) {
    const double f = discFormFactorEstimate({0, 0, 0}, {0, 0, 1}, {0, 0, h}, {0, 0, -1}, kPi * R * R);
    EXPECT_NEAR(f, R * R / (R * R + h * h), 1e-15);
  }
}

TEST(DiscEstimate, CosinesBackFacingAndClamp) {
  // Off axis: d² = 2, cosθx = 1/√2, source facing x exactly (cosθy = 1), area 1.
  const Vec3 ny = Vec3(-1, 0, -1).normalized();
  EXPECT_NEAR(discFormFactorEstimate({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, ny, 1.0), 1.0 / (2 * kPi + 1) / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(discFormFactorEstimate({0, 0, 0}, {0, 0, -1}, {0, 0, 1}, {0, 0, -1}, 1.0), 0);
  EXPECT_EQ(discFormFactorEstimate({0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, 1.0), 0);
  EXPECT_EQ(discFormFactorEstimate({0, 0, 0}, {0, 0, 1}, {0, 0, 0}, {0, 0, -1}, 1.0), 0);
  const double huge = discFormFactorEstimate({0, 0, 0}, {0, 0, 1}, {0, 0, 1e-9}, {0, 0, -1}, 1e6);
  EXPECT_LE(huge, 1.0);
  EXPECT_GT(huge, 0.999);
}

}  // namespace
}  // namespace radmesh
