// Tests of the leaves' linear radiosity (solver/linear_source.h): exact on a linear field,
// mean-preserving, non-negative or within its neighbours at a jump, blind across creases and
// materials, and ray origins that follow it.
#include "solver/linear_source.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/random.h"
#include "scene/obj_reader.h"

namespace radmesh {
namespace {

const char* const kGreyRedMtl = "newmtl grey\nKd 0.5 0.5 0.5\nnewmtl red\nKd 0.6 0.1 0.1\n";
// The floor y = 0, facing up, 1 x 1 (vertices 1-4).
const char* const kGreyFloor = "usemtl grey\nv 0 0 0\nv 0 0 1\nv 1 0 1\nv 1 0 0\nf 1 2 3 4\n";
// After kGreyFloor: a wall x = 0 facing +x on the floor's edge x = 0 (a crease), and a second floor
// square x in [1, 2] on its edge x = 1, of material `second` (both share the floor's vertices).
std::string wallAndSecondFloor(const std::string& second) {
  return "v 0 1 0\nv 0 1 1\nv 2 0 1\nv 2 0 0\nusemtl grey\nf 1 5 6 2\nusemtl " + second + "\nf 4 3 7 8\n";
}
// A trapezoid (no two sides parallel but one pair), facing up: its area centroid is not the
// mean of its corners.
const char* const kTrapezoid = "usemtl grey\nv 0 0 0\nv 0.5 0 1\nv 1.5 0 1\nv 3 0 0\nf -4 -3 -2 -1\n";

/// The surfaces under a sky (the reader asks for a light; none of these tests solves).
Scene scene(const std::string& faces) {
  std::istringstream in("mtllib m.mtl\n" + faces);
  SceneLighting lighting;
  lighting.sky = Rgb::grey(1);
  return parseObj(
      in, "linear.obj",
      [](const std::string&) -> std::unique_ptr<std::istream> { return std::make_unique<std::istringstream>(kGreyRedMtl); }, lighting);
}

/// Splits every leaf of patch p `levels` times: 4^levels leaves.
void splitUniformly(RadiosityMesh& mesh, std::uint32_t p, int levels) {
  std::vector<ElementId> leaves{mesh.topElement(p)};
  for (int l = 0; l < levels; ++l) {
    std::vector<ElementId> next;
    for (const ElementId e : leaves) {
      const ElementId first = mesh.split(e);
      for (int k = 0; k < 4; ++k) next.push_back(first + static_cast<ElementId>(k));
    }
    leaves = next;
  }
}

/// Each leaf's value: field(centroid), which is the leaf's mean for a linear field.
template <class Field>
std::vector<Rgb> sampled(const RadiosityMesh& mesh, const std::vector<ElementId>& leaves, Field field) {
  std::vector<Rgb> b(mesh.elementCount());
  for (const ElementId e : leaves) b[e] = field(mesh.centroid(e));
  return b;
}

TEST(LinearSource, RecoversALinearField) {
  // B = (1 + 2x + z, 3 − x, 0.5 + 0.25z), positive everywhere: the least-squares plane through
  // exact samples of a plane is that plane, at the square's edges too (one-sided neighbours),
  // and no corner is negative, so nothing scales it down. Only rounding (of the float
  // centroids, ~1e-7) separates the result from the field's gradient.
  const Scene s = scene(kGreyFloor);
  RadiosityMesh mesh(s);
  splitUniformly(mesh, 0, 3);
  const std::vector<ElementId> leaves = mesh.leaves();
  ASSERT_EQ(leaves.size(), 64u);
  const auto b = sampled(mesh, leaves, [](const Vec3& x) {
    return Rgb{1 + 2 * x.x() + x.z(), 3 - x.x(), 0.5 + 0.25 * x.z()};
  });
  const std::vector<RadiosityGradient> g = radiosityGradients(mesh, leaves, b, SlopeLimit::NonNegative);
  const std::array<Vec3, 3> exact{Vec3(2, 0, 1), Vec3(-1, 0, 0), Vec3(0, 0, 0.25)};
  for (std::size_t i = 0; i < leaves.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_LT((g[i].channel[c] - exact[c]).norm(), 1e-5) << "leaf " << leaves[i] << " channel " << c;
}

TEST(LinearSource, KeepsTheLeafMeanExactly) {
  // The solver shoots B(x) = B̄ + ∇B·(x − c) from uniform points of the leaf; that is unbiased
  // only if c is the leaf's area centroid, where the linear part averages to zero. Over a
  // triangle (a, b, c) a linear function's mean is its value at (a + b + c)/3, and a quad is two
  // triangles, so the exact mean is computed here independently of RadiosityMesh::centroid.
  // A trapezoid, where the corners' mean is 0.17 away from the area centroid, with a steep field:
  // only the float rounding of the stored centroid (about 1e-7) may show.
  const Scene s = scene(kTrapezoid);
  RadiosityMesh mesh(s);
  splitUniformly(mesh, 0, 2);
  const std::vector<ElementId> leaves = mesh.leaves();
  const auto b = sampled(mesh, leaves, [](const Vec3& x) { return Rgb::grey(10 + 4 * x.x() - 3 * x.z()); });
  const std::vector<RadiosityGradient> g = radiosityGradients(mesh, leaves, b, SlopeLimit::NonNegative);
  int sloped = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const ElementId e = leaves[i];
    ASSERT_EQ(mesh.cornerCount(e), 4);
    const Vec3 p0 = mesh.corner(e, 0), p1 = mesh.corner(e, 1), p2 = mesh.corner(e, 2), p3 = mesh.corner(e, 3);
    const double a1 = 0.5 * (p1 - p0).cross(p2 - p0).norm(), a2 = 0.5 * (p2 - p0).cross(p3 - p0).norm();
    const Vec3 centroid = ((p0 + p1 + p2) * (a1 / 3) + (p0 + p2 + p3) * (a2 / 3)) / (a1 + a2);
    const Rgb mean = g[i].at(b[e], centroid - mesh.centroid(e));
    if (g[i].channel[0].norm() > 0) ++sloped;
    EXPECT_NEAR(mean.r, b[e].r, 1e-5) << "leaf " << e;
  }
  EXPECT_GT(sloped, 0);  // the test saw slopes at all
}

TEST(LinearSource, StaysNonNegativeAtAShadowEdge) {
  // A step (lit 1, shadowed 0.01, at x = 0.5) is no plane: the leaves beside it get slopes
  // steep enough to make their dark corners negative, which the scaling must prevent (a
  // negative B would shoot negative power). Far from the step (all neighbours equal) the
  // leaves stay flat.
  const Scene s = scene(kGreyFloor);
  RadiosityMesh mesh(s);
  splitUniformly(mesh, 0, 3);
  const std::vector<ElementId> leaves = mesh.leaves();
  const auto b = sampled(mesh, leaves, [](const Vec3& x) { return Rgb::grey(x.x() < 0.5 ? 1.0 : 0.01); });
  const std::vector<RadiosityGradient> g = radiosityGradients(mesh, leaves, b, SlopeLimit::NonNegative);
  int scaled = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const ElementId e = leaves[i];
    const double x = mesh.centroid(e).x();
    if (std::abs(x - 0.5) > 0.2) EXPECT_EQ(g[i].channel[0].norm(), 0.0) << "leaf " << e;
    double darkest = 1e300;
    for (int k = 0; k < mesh.cornerCount(e); ++k)
      darkest = std::min(darkest, g[i].at(b[e], mesh.corner(e, k) - mesh.centroid(e)).r);
    EXPECT_GE(darkest, -1e-12) << "leaf " << e;
    if (g[i].channel[0].norm() > 0 && darkest < 1e-9) ++scaled;
  }
  EXPECT_GT(scaled, 0);  // some slope was steep enough to need the scaling
}

TEST(LinearSource, WithinNeighboursMakesNoNewExtremum) {
  // A shadow edge across two leaves: lit 1 for x < 0.375, then 0.7 and 0.4 on the two columns
  // the edge crosses, shadowed 0.1 beyond. With WithinNeighbours (the vertex gather's point
  // reads) no corner leaves [0.1, 1] and the two columns beside the edge, each the extreme of
  // its neighbours, stay flat, while the crossed columns keep a slope. With NonNegative (the
  // sources) those two columns do slope, which is the difference the limit makes.
  const Scene s = scene(kGreyFloor);
  RadiosityMesh mesh(s);
  splitUniformly(mesh, 0, 3);
  const std::vector<ElementId> leaves = mesh.leaves();
  const auto b = sampled(mesh, leaves, [](const Vec3& x) {
    return Rgb::grey(x.x() < 0.375 ? 1.0 : x.x() < 0.5 ? 0.7 : x.x() < 0.625 ? 0.4 : 0.1);
  });
  const std::vector<RadiosityGradient> limited = radiosityGradients(mesh, leaves, b, SlopeLimit::WithinNeighbours);
  const std::vector<RadiosityGradient> free = radiosityGradients(mesh, leaves, b, SlopeLimit::NonNegative);
  int crossedSloped = 0, besideSlopedFree = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const ElementId e = leaves[i];
    const double x = mesh.centroid(e).x();
    for (int k = 0; k < mesh.cornerCount(e); ++k) {
      const double value = limited[i].at(b[e], mesh.corner(e, k) - mesh.centroid(e)).r;
      EXPECT_GE(value, 0.1 - 1e-12) << "leaf " << e << " corner " << k;
      EXPECT_LE(value, 1.0 + 1e-12) << "leaf " << e << " corner " << k;
    }
    const bool beside = std::abs(x - 0.3125) < 1e-6 || std::abs(x - 0.6875) < 1e-6;
    const bool crossed = std::abs(x - 0.4375) < 1e-6 || std::abs(x - 0.5625) < 1e-6;
    if (beside) {
      EXPECT_EQ(limited[i].channel[0].norm(), 0.0) << "leaf " << e;
      if (free[i].channel[0].norm() > 0) ++besideSlopedFree;
    }
    if (crossed && limited[i].channel[0].norm() > 0) ++crossedSloped;
  }
  EXPECT_EQ(crossedSloped, 16);
  EXPECT_EQ(besideSlopedFree, 16);
}

TEST(LinearSource, ACreaseOrAMaterialBoundaryIsNotASlope) {
  // Each surface is constant but they differ: a floor (1) meeting a wall (5) at a crease, and
  // beside it a red floor (3) in the same plane. The value jumps are real discontinuities, so
  // every leaf must stay flat; reading its neighbours across them would tilt the leaves
  // along the shared edges.
  // The control: with the second floor grey too, its jump is read as a slope, which shows
  // the three patches are connected (they share vertices) and the first run's zeros are the
  // filter's doing.
  for (const std::string second : {"red", "grey"}) {
    const Scene s = scene(kGreyFloor + wallAndSecondFloor(second));
    RadiosityMesh mesh(s);
    ASSERT_EQ(mesh.patchCount(), 3u);
    for (std::uint32_t p = 0; p < 3; ++p) splitUniformly(mesh, p, 2);
    const std::vector<ElementId> leaves = mesh.leaves();
    std::vector<Rgb> b(mesh.elementCount());
    const std::array<double, 3> value{1, 5, 3};
    for (const ElementId e : leaves) b[e] = Rgb::grey(value[mesh.patch(e)]);
    const std::vector<RadiosityGradient> g = radiosityGradients(mesh, leaves, b, SlopeLimit::NonNegative);
    int sloped = 0;
    for (std::size_t i = 0; i < leaves.size(); ++i) {
      if (g[i].channel[0].norm() == 0) continue;
      ++sloped;
      // Only the two floors' leaves along their shared edge x = 1 may tilt, and only in the
      // grey-grey run: the crease at x = 0 never.
      EXPECT_EQ(second, "grey") << "leaf " << leaves[i];
      EXPECT_NE(mesh.patch(leaves[i]), 1u) << "wall leaf " << leaves[i];
      EXPECT_NEAR(std::abs(mesh.centroid(leaves[i]).x() - 1), 0.125, 1e-6) << "leaf " << leaves[i];
    }
    EXPECT_EQ(sloped, second == "grey" ? 8 : 0) << second;
  }
}

/// ∫x·f / ∫f over triangle (v0, v1, v2) for f linear with corner values f_i, and ∫f: with
/// ∫λ_iλ_j = A/12 (i ≠ j) and A/6 (i = j), ∫x·f = (A/12) Σ_i f_i (v0 + v1 + v2 + v_i).
struct Moments {
  Vec3 first = Vec3::Zero();
  double mass = 0;
};
Moments triangleMoments(const Vec3& v0, const Vec3& v1, const Vec3& v2, double f0, double f1, double f2) {
  const double area = 0.5 * (v1 - v0).cross(v2 - v0).norm();
  const Vec3 sum = v0 + v1 + v2;
  return {(area / 12) * (f0 * (sum + v0) + f1 * (sum + v1) + f2 * (sum + v2)), area * (f0 + f1 + f2) / 3};
}

TEST(LinearSource, OriginsFollowTheLinearRadiosity) {
  // Points drawn by sampleLinearDensity must have density ∝ s(x), the channel sum of the
  // leaf's linear radiosity: their mean is then ∫x·s / ∫s, computed here in closed form (per
  // triangle of the quad, as above). Uniform points (the constant leaf) would sit at the area
  // centroid instead, 0.05-0.1 away for this steep a slope. N = 200 000 points: the sample
  // mean's standard error is the points' spread / sqrt(N) (~6e-4 here); accept 5 of them.
  const Scene s = scene(kTrapezoid);
  RadiosityMesh mesh(s);
  const ElementId e = mesh.topElement(0);
  RadiosityGradient g;
  g.channel[0] = Vec3(0.6, 0, 0);
  g.channel[1] = Vec3(0.3, 0, -0.5);
  g.channel[2] = Vec3(0, 0, 0);
  const Rgb mean{1.0, 0.8, 0.5};
  std::array<Vec3, 4> p;
  std::array<double, 4> f{};
  for (int k = 0; k < 4; ++k) {
    p[k] = mesh.corner(e, k);
    f[k] = g.at(mean, p[k] - mesh.centroid(e)).sum();
    ASSERT_GE(f[k], 0.0);
  }
  const Moments t1 = triangleMoments(p[0], p[1], p[2], f[0], f[1], f[2]);
  const Moments t2 = triangleMoments(p[0], p[2], p[3], f[0], f[2], f[3]);
  const Vec3 expected = (t1.first + t2.first) / (t1.mass + t2.mass);

  const std::vector<ElementId> leaf{e};
  const std::vector<RadiosityGradient> slope{g};
  std::vector<Rgb> b(mesh.elementCount());
  b[e] = mean;
  const LinearDensity density = linearDensities(mesh, leaf, slope, b)[0];
  constexpr int kPoints = 200000;
  RandomStream rng(7, 0, 0);
  Vec3 sum = Vec3::Zero(), squares = Vec3::Zero();
  for (int i = 0; i < kPoints; ++i) {
    const std::array<double, 6> u{rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform()};
    const Vec3 x = sampleLinearDensity(mesh, e, density, u);
    sum += x;
    squares += x.cwiseProduct(x);
  }
  const Vec3 m = sum / kPoints;
  const Vec3 spread = (squares / kPoints - m.cwiseProduct(m)).cwiseMax(0.0).cwiseSqrt();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], expected[k], 5 * spread[k] / std::sqrt(kPoints) + 1e-12) << "coordinate " << k;
  EXPECT_GT((expected - mesh.centroid(e)).norm(), 0.05);  // the slope moved the mean measurably
}

}  // namespace
}  // namespace radmesh
