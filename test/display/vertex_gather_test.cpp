// Tests of the vertex gather (the displayed radiosity evaluated at each vertex) and of the
// display refinement that splits where the Gouraud surface misses it.
#include "display/vertex_gather.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>
#include <sstream>
#include <vector>

#include "formfactor/formfactor.h"
#include "scene/obj_reader.h"
#include "display/display_refine.h"
#include "plain_gather.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

/// Stores each leaf's emission as its radiosity: the solved state of a scene whose only
/// non-emitters are lit directly and whose emitters are black (every bounce reads B − E = 0).
void storeEmission(RadiosityMesh& mesh) {
  std::vector<Rgb> b(mesh.elementCount());
  for (ElementId e = 0; e < mesh.elementCount(); ++e) b[e] = mesh.material(e).emission;
  mesh.storeRadiosity(b);
}

/// Splits patch p's top element, then each of its children: 16 leaves, 25 vertices on a quad.
void splitTwice(RadiosityMesh& mesh, std::uint32_t p) {
  const ElementId first = mesh.split(mesh.topElement(p));
  for (int k = 0; k < 4; ++k) mesh.split(first + k);
}

/// parallel_squares with its emitter switched off under a sky of B_sky = 1 (Scene::sky); with
/// `withSquare` false the square above the receiver is gone too.
Scene parallelSquaresUnderASky(bool withSquare) {
  Scene scene = loadScene("parallel_squares");
  for (Material& m : scene.materials) m.emission = Rgb{};
  if (!withSquare) scene.patches.resize(1);  // the receiver only
  scene.sky = Rgb::grey(1);
  return scene;
}

Vec3 vertexPosition(const RadiosityMesh& mesh, std::size_t v) {
  const auto& p = mesh.surface().point(mesh.surface().vertex_handle(static_cast<unsigned>(v)));
  return {p[0], p[1], p[2]};
}

/// A bound on the standard deviation of the direct light's estimate at receiver point x of
/// parallel_squares (the unit emitter, E = 1, one above) from n shadow rays: each ray gives
/// E·G(x, y)·A (y uniform on the emitter, A = 1), a value within [min G, max G], so its
/// standard deviation is at most (max − min)/2 (Popoviciu) and the mean's (max − min)/(2√n)
/// for independent samples (the Latin hypercube only lowers it). Bounds of G from a 21×21 grid
/// plus the corners, ×1.1 for the grid's gaps.
double directLightSigma(const Vec3& x, double n) {
  double low = 1e9, high = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const double g = pointKernel(x, Vec3(0, 1, 0), Vec3(i / 20.0, 1, j / 20.0), Vec3(0, -1, 0));
      low = std::min(low, g);
      high = std::max(high, g);
    }
  return 1.1 * (high - low) / (2 * std::sqrt(n));
}

TEST(VertexGather, DirectLightAtEveryVertexMatchesLambertsFormula) {
  // parallel_squares: a black unit emitter (E = 1) 1 above a receiver with ρ = 0.5. Nothing
  // else reflects, so at a receiver point x: B(x) = ρ·E·F(x→emitter), F by Lambert's formula,
  // and at an emitter point B = E exactly. The receiver is split twice: 25 vertices.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  splitTwice(mesh, 0);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 256;
  options.bounceRays = 16;
  const std::vector<Rgb> b = gatherVertexRadiosity(mesh, visibility, options);
  ASSERT_EQ(b.size(), mesh.surface().n_vertices());

  std::vector<Vec3> emitter;
  for (int k = 0; k < 4; ++k) emitter.push_back(scene.corner(scene.patches[1], k));
  const Rgb emission = scene.materials[scene.patches[1].material].emission;  // π·Ke ≈ 1
  const double n = options.lightSamples;
  int receiverVertices = 0;
  for (std::size_t v = 0; v < b.size(); ++v) {
    const Vec3 x = vertexPosition(mesh, v);
    if (x.y() > 0.5) {
      EXPECT_EQ(b[v], emission) << "emitter vertex " << v;  // E + 0·H
      continue;
    }
    ++receiverVertices;
    const Vec3 up(0, 1, 0);
    const double f = pointToPolygonFormFactor(x, up, emitter);
    // Tolerance: 4σ (directLightSigma), plus the 1e-3 nudge into the face: |∇F|·|Δx| < 1e-3.
    const double sigma = directLightSigma(x, n);
    EXPECT_NEAR(b[v].r, 0.5 * f, 0.5 * (4 * sigma) + 1e-3) << "receiver vertex at " << x.transpose();
    EXPECT_EQ(b[v].r, b[v].g);  // grey scene
  }
  EXPECT_EQ(receiverVertices, 25);
}

TEST(VertexGather, ShadowedVertexGetsNoDirectLight) {
  // small_occluder: the floor's centre (0, 0, 0) is in the umbra (|x|, |z| < 0.067) of a black
  // occluder, and everything else is black, so B = 0 there exactly; a floor corner is lit.
  const Scene scene = loadScene("small_occluder");
  RadiosityMesh mesh(scene);
  mesh.split(mesh.topElement(0));  // the floor's centre becomes a vertex
  storeEmission(mesh);
  const Visibility visibility(scene);
  const std::vector<Rgb> b = gatherVertexRadiosity(mesh, visibility, test::plainGather());
  bool sawCentre = false;
  for (std::size_t v = 0; v < b.size(); ++v) {
    const Vec3 x = vertexPosition(mesh, v);
    if (x.y() != 0) continue;
    if (x.norm() < 1e-12) {
      sawCentre = true;
      EXPECT_EQ(b[v], Rgb{});
    } else if (std::abs(x.x()) == 1 && std::abs(x.z()) == 1) {
      EXPECT_GT(b[v].r, 0);
    }
  }
  EXPECT_TRUE(sawCentre);
}

TEST(VertexGather, DirectLightIsExactWhereFullyLitAndStopsAfterItsPilot) {
  // parallel_squares: every receiver point sees the whole emitter, so every shadow ray arrives
  // and the ratio estimator returns the closed form ρ·E·F (Lambert) with no noise at all, to
  // rounding (1e-12 relative), after its 32-ray pilot of the 256 asked for. The plain estimate
  // of the same 256 rays differs from it by more than rounding.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 256;
  options.bounceRays = 0;
  VertexGatherOptions plainOptions = options;
  plainOptions.ratioEstimator = false;
  const PointGather gather(mesh, visibility, options), plainGather(mesh, visibility, plainOptions);
  std::vector<Vec3> emitter;
  for (int k = 0; k < 4; ++k) emitter.push_back(scene.corner(scene.patches[1], k));
  const double rhoE = 0.5 * scene.materials[scene.patches[1].material].emission.r;
  int plainOff = 0, points = 0;
  for (double px : {0.05, 0.3, 0.5, 0.95})
    for (double pz : {0.05, 0.5, 0.8}) {
      const Vec3 x(px, 0, pz);
      const double exact = rhoE * pointToPolygonFormFactor(x, Vec3(0, 1, 0), emitter);
      std::uint64_t rays = 0, plainRays = 0;
      const GatherSample sample = gather.radiosityAt(x, 0, 7, static_cast<std::uint64_t>(points), rays);
      const GatherSample plain = plainGather.radiosityAt(x, 0, 7, static_cast<std::uint64_t>(points), plainRays);
      ++points;
      EXPECT_NEAR(sample.radiosity.r, exact, 1e-12 * exact) << "at " << x.transpose();
      EXPECT_EQ(sample.luminanceVariance, 0) << "at " << x.transpose();
      EXPECT_EQ(rays, 32u) << "at " << x.transpose();
      EXPECT_EQ(plainRays, 256u);
      if (std::abs(plain.radiosity.r - exact) > 1e-9 * exact) ++plainOff;
    }
  EXPECT_GT(plainOff, points / 2);
}

TEST(VertexGather, PenumbraDirectLightMatchesLambertsFormulaOverTheVisiblePart) {
  // small_occluder at floor points (px, 0, 0.03) in the penumbra. Seen from x = (px, 0, pz)
  // the occluder's square (half-size 0.1 at y = 0.5) covers, on the emitter's plane y = 2, the
  // square of half-size 0.4 centred at (−3px, −3pz) (central projection, scale 2 / 0.5 = 4),
  // so the part of the emitter x sees is the emitter minus the rectangle where the two squares
  // overlap, and the exact direct light is ρ·E·(F(emitter) − F(overlap)), both by Lambert's
  // formula. At pz = 0.03 the overlap spans the emitter's z and x ∈ [−0.2, 0.4 − 3px]: the
  // visible area share is 0.25 / 0.4 / 0.55 / 0.7 at px = 0.10 / 0.12 / 0.14 / 0.16.
  // Tolerance: 4σ of an estimate of the visible share from 1024 independent samples,
  // σ ≤ 1.05 · √(V(1 − V) / 1024) ≤ 1.05 · 0.5 / 32 (the kernel varies by under 5 % over the
  // emitter seen from 2 below), times ρ·E·F(emitter); the nets' error is smaller still. An
  // estimate that ignored the occluder would be off by (1 − V) ≥ 0.3 of that, far outside.
  const Scene scene = loadScene("small_occluder");
  RadiosityMesh mesh(scene);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 1024;
  options.bounceRays = 0;
  const PointGather gather(mesh, visibility, options);
  std::uint32_t lightPatch = 0;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p)
    if (scene.materials[scene.patches[p].material].emission.r > 0) lightPatch = p;
  const Patch& light = scene.patches[lightPatch];
  std::vector<Vec3> emitter;
  for (int k = 0; k < light.cornerCount; ++k) emitter.push_back(scene.corner(light, k));
  ASSERT_EQ(emitter.size(), 4u);
  const double rhoE = scene.materials[scene.patches[0].material].reflectance.r * scene.materials[light.material].emission.r;
  const Vec3 up(0, 1, 0);
  for (double px : {0.10, 0.12, 0.14, 0.16}) {
    const double pz = 0.03;
    const Vec3 x(px, 0, pz);
    // The overlap: each emitter corner clamped into it keeps the emitter's winding.
    const double xLow = std::max(-0.2, -3 * px - 0.4), xHigh = std::min(0.2, -3 * px + 0.4);
    const double zLow = std::max(-0.2, -3 * pz - 0.4), zHigh = std::min(0.2, -3 * pz + 0.4);
    std::vector<Vec3> overlap;
    for (const Vec3& c : emitter) overlap.emplace_back(std::clamp(c.x(), xLow, xHigh), c.y(), std::clamp(c.z(), zLow, zHigh));
    const double unoccluded = rhoE * pointToPolygonFormFactor(x, up, emitter);
    const double exact = unoccluded - rhoE * pointToPolygonFormFactor(x, up, overlap);
    std::uint64_t rays = 0;
    const GatherSample sample = gather.radiosityAt(x, 0, 1, 2, rays);
    EXPECT_NEAR(sample.radiosity.r, exact, 4 * 1.05 * 0.5 / 32 * unoccluded) << "at x = " << px;
    EXPECT_GT(rays, 32u) << "a penumbra point goes past the pilot, at x = " << px;
    EXPECT_GT(sample.luminanceVariance, 0) << "in the penumbra the estimate has noise and says so, at x = " << px;
  }
}

TEST(VertexGather, SameSeedSameValuesWhateverTheThreads) {
  // small_occluder's floor split four times (0.125 apart): the vertices at |x|, |z| = 0.125
  // lie in the occluder's penumbra, where the direct light is an estimate (elsewhere the
  // ratio estimator makes it exact, the same for every seed).
  const Scene scene = loadScene("small_occluder");
  RadiosityMesh mesh(scene);
  splitTwice(mesh, 0);
  for (ElementId e : mesh.leaves())
    if (mesh.patch(e) == 0) {
      const ElementId first = mesh.split(e);
      for (int k = 0; k < 4; ++k) mesh.split(first + k);
    }
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions one = test::plainGather(), two = test::plainGather();
  one.threads = 1;
  two.threads = 2;
  EXPECT_EQ(gatherVertexRadiosity(mesh, visibility, one), gatherVertexRadiosity(mesh, visibility, two));
  two.seed = 2;
  EXPECT_NE(gatherVertexRadiosity(mesh, visibility, one), gatherVertexRadiosity(mesh, visibility, two));
}

TEST(VertexGather, EscapingBounceRaysSeeTheSky) {
  // parallel_squares with its emitter switched off and a sky of B_sky = 1 (Scene::sky): at a
  // receiver point x the bounce rays that escape bring B_sky, those that hit the black square
  // above bring 0, so B(x) = ρ·B_sky·(1 − F(x→square)), F by Lambert's formula.
  const Scene scene = parallelSquaresUnderASky(true);
  RadiosityMesh mesh(scene);
  splitTwice(mesh, 0);
  storeEmission(mesh);  // all zero: nothing emits
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 16;
  options.bounceRays = 256;
  const std::vector<Rgb> b = gatherVertexRadiosity(mesh, visibility, options);
  std::vector<Vec3> square;
  for (int k = 0; k < 4; ++k) square.push_back(scene.corner(scene.patches[1], k));
  for (std::size_t v = 0; v < b.size(); ++v) {
    const Vec3 x = vertexPosition(mesh, v);
    if (x.y() > 0.5) continue;
    const double f = pointToPolygonFormFactor(x, Vec3(0, 1, 0), square);
    // Each bounce ray is a Bernoulli trial (escapes with probability 1 − F), so the mean's
    // standard deviation is at most 0.5/√N for independent rays (the 16×16 strata only lower
    // it): 4σ of ρ·B_sky·(escaped fraction), plus the 1e-3 nudge (|∇F|·|Δx| < 1e-3).
    const double sigma = 0.5 / std::sqrt(static_cast<double>(options.bounceRays));
    EXPECT_NEAR(b[v].r, 0.5 * (1 - f), 0.5 * 4 * sigma + 1e-3) << "receiver vertex at " << x.transpose();
  }
}

/// perpendicular_squares (floor patch 0, wall patch 1) with the wall's emission off and its
/// ρ = 0.5 (the floor's is 0.5), lit by a sky of B_sky = 1.
Scene perpendicularSquaresUnderASky() {
  Scene scene = loadScene("perpendicular_squares");
  Material& wallMaterial = scene.materials[scene.patches[1].material];
  wallMaterial.emission = Rgb{};
  wallMaterial.reflectance = Rgb::grey(0.5);
  scene.sky = Rgb::grey(1);
  return scene;
}

TEST(VertexGather, NearHitsGatherWhereTheyLandNotTheLeafsValue) {
  // perpendicular_squares with its wall's emission off (wall ρ_w = 0.5, floor ρ_f = 0.5), lit
  // by a sky of B_sky = 1, every leaf storing 0 (one leaf per square). At x on the wall, a
  // bounce ray that escapes brings 1; one that hits the floor at y is a near hit at radius 2
  // (|x − y| < 1.5 < 2·√1), so it brings the radiosity gathered at y, whose bounce rays escape (1) or read
  // the wall's stored 0: ρ_f·(1 − F(y→wall)). So
  //   B(x) = ρ_w·[1 − F(x→floor) + ρ_f·(F(x→floor) − ∫ F(y→wall)·K(x, y) dy)],
  // F by Lambert's formula, the integral by the midpoint rule. Reading the floor's leaf (radius
  // 0) gives ρ_w·(1 − F(x→floor)) instead: the light the floor reflects is lost.
  const Scene scene = perpendicularSquaresUnderASky();
  const std::uint32_t floor = 0, wall = 1;
  RadiosityMesh mesh(scene);
  storeEmission(mesh);  // all zero: nothing emits
  const Visibility visibility(scene);

  const Vec3 x(0, 0.25, 0.5), wallNormal(1, 0, 0), up(0, 1, 0);
  std::vector<Vec3> floorCorners, wallCorners;
  for (int k = 0; k < 4; ++k) {
    floorCorners.push_back(scene.corner(scene.patches[floor], k));
    wallCorners.push_back(scene.corner(scene.patches[wall], k));
  }
  const double fFloor = pointToPolygonFormFactor(x, wallNormal, floorCorners);
  auto seenWall = [&](int n) {  // ∫ F(y→wall)·K(x, y) dy over the floor, midpoint rule n×n
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec3 y((i + 0.5) / n, 0, (j + 0.5) / n);
        sum += pointToPolygonFormFactor(y, up, wallCorners) * pointKernel(x, wallNormal, y, up);
      }
    return sum / (static_cast<double>(n) * n);
  };
  const double fine = seenWall(200);
  // The rule's error: the change from halving its cells bounds it (the error falls as the
  // cell size squared, so the 200×200 rule is within a third of that change).
  const double quadrature = std::abs(fine - seenWall(100));
  const double exact = 0.5 * (1 - fFloor + 0.5 * (fFloor - fine));

  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 0;
  options.bounceRays = 16384;
  options.nearHitRadius = 2;
  // Each bounce ray brings a value in [0, 1], so its standard deviation is at most 0.5 and the
  // mean's 0.5/√N for independent rays (the strata only lower it): 4σ of ρ_w·H.
  const double tolerance = 0.5 * 4 * 0.5 / std::sqrt(static_cast<double>(options.bounceRays)) + 0.5 * quadrature;
  std::uint64_t rays = 0;
  const GatherSample near = PointGather(mesh, visibility, options).radiosityAt(x, wall, 0, 0, rays);
  EXPECT_NEAR(near.radiosity.r, exact, tolerance);
  EXPECT_GT(rays, static_cast<std::uint64_t>(options.bounceRays));  // the near hits' own rays

  options.nearHitRadius = 0;  // read the floor's stored 0
  const GatherSample read = PointGather(mesh, visibility, options).radiosityAt(x, wall, 0, 0, rays);
  EXPECT_NEAR(read.radiosity.r, 0.5 * (1 - fFloor), tolerance);
  EXPECT_GT(std::abs(near.radiosity.r - read.radiosity.r), 2 * tolerance);  // the two tell apart
}

TEST(DisplayRefine, SpendsTheBudgetAtTheShadow) {
  // small_occluder from its unsplit floor: the only sharp detail is the occluder's shadow
  // (penumbra within |x|, |z| < 0.2); away from it the direct light varies slowly. Leaves near
  // the shadow must come out much smaller than leaves far from it, and the budget is spent.
  const Scene scene = loadScene("small_occluder");
  RadiosityMesh mesh(scene);
  storeEmission(mesh);
  const Visibility visibility(scene);
  DisplayRefineOptions options;
  options.gather = test::plainGather();
  options.targetLeaves = 150;
  options.minChildArea = 1e-5;
  DisplayRefineStats stats;
  const std::vector<Rgb> b = refineForDisplay(mesh, visibility, options, &stats);
  EXPECT_EQ(b.size(), mesh.surface().n_vertices());
  EXPECT_LE(mesh.leafCount(), options.targetLeaves);
  EXPECT_GT(mesh.leafCount(), options.targetLeaves - 3);
  EXPECT_EQ(stats.splits * 3 + scene.patches.size(), mesh.leafCount());
  EXPECT_EQ(stats.stop, DisplayRefineStop::Budget);
  double nearArea = 0, farArea = 0;
  int nearCount = 0, farCount = 0;
  for (ElementId e : mesh.leaves()) {
    if (mesh.patch(e) != 0) continue;  // the floor
    const Vec3 c = mesh.centroid(e);
    const double r = std::max(std::abs(c.x()), std::abs(c.z()));
    if (r < 0.3) {
      nearArea += mesh.area(e);
      ++nearCount;
    } else if (r > 0.6) {
      farArea += mesh.area(e);
      ++farCount;
    }
  }
  ASSERT_GT(nearCount, 0);
  ASSERT_GT(farCount, 0);
  EXPECT_LT(nearArea / nearCount, 0.25 * farArea / farCount);
}

/// parallel_squares' receiver alone under a sky of B_sky = 1, in 4 × 4 leaves storing 0, with
/// its visibility: every bounce ray escapes, so every gathered point reads ρ·B_sky = 0.5
/// exactly. Built in place (the mesh and the visibility refer to the scene).
struct OpenSkyReceiver {
  Scene scene = parallelSquaresUnderASky(false);
  RadiosityMesh mesh{scene};
  Visibility visibility{scene};
  OpenSkyReceiver() {
    splitTwice(mesh, 0);
    storeEmission(mesh);
  }
};

TEST(DisplayRefine, StopsAndSaysSoWhereNothingIsMeasurable) {
  // parallel_squares' receiver alone under a sky of B_sky = 1: every bounce ray escapes, so the
  // gathered radiosity is ρ·B_sky = 0.5 exactly at every point, with zero variance, and the
  // Gouraud surface is exact. No leaf has an error to split for, whatever the budget.
  OpenSkyReceiver open;
  RadiosityMesh& mesh = open.mesh;
  const Visibility& visibility = open.visibility;
  DisplayRefineOptions options;
  options.gather = test::plainGather();
  options.targetLeaves = 100;
  DisplayRefineStats stats;
  const std::vector<Rgb> b = refineForDisplay(mesh, visibility, options, &stats);
  EXPECT_EQ(stats.splits, 0u);
  EXPECT_EQ(mesh.leafCount(), 16u);
  EXPECT_EQ(stats.stop, DisplayRefineStop::NoneMeasurable);
  for (std::size_t v = 0; v < b.size(); ++v) {
    if (vertexPosition(mesh, v).y() < 0.5) {
      EXPECT_DOUBLE_EQ(b[v].r, 0.5) << "receiver vertex " << v;
    }
  }
}

TEST(DisplayRefine, AMidpointThatIsAlreadyAVertexIsReadNotGathered) {
  // The open-sky receiver's 4 × 4 leaves with one inner leaf split once more: each of its 4
  // edge neighbours then has a T-vertex at the midpoint of the edge they share, gathered with
  // the mesh's vertices. The midpoint of an edge two tested leaves share whole is gathered once:
  // the 4 × 4 grid's 24 inner edges less the split leaf's 4 (now T-junctions), and the 4 inner
  // edges of its children: 24. Every other test point of the 19 leaves' 5 is gathered, and
  // under the sky a test point's cost is exactly its bounce rays (no emitter, no near hits).
  // Nothing is measurable, so there is one round.
  OpenSkyReceiver open;
  RadiosityMesh& mesh = open.mesh;
  ElementId inner = kNoElement;
  for (ElementId e : mesh.leaves()) {
    const Vec3 c = mesh.centroid(e);
    if (c.x() > 0.25 && c.x() < 0.5 && c.z() > 0.25 && c.z() < 0.5) inner = e;
  }
  ASSERT_NE(inner, kNoElement);
  mesh.split(inner);
  ASSERT_EQ(mesh.leafCount(), 19u);
  DisplayRefineOptions options;
  options.gather = test::plainGather();
  options.targetLeaves = 100;
  DisplayRefineStats stats;
  refineForDisplay(mesh, open.visibility, options, &stats);
  EXPECT_EQ(stats.rounds, 0);
  EXPECT_EQ(stats.testPoints, 19u * 5);
  EXPECT_EQ(stats.testPointsAtVertices, 4u);
  EXPECT_EQ(stats.testPointsShared, 24u);
  EXPECT_EQ(stats.testPointRays, (19u * 5 - 4 - 24) * static_cast<std::uint64_t>(options.gather.bounceRays));
}

TEST(DisplayRefine, TwoLeavesShareTheirCommonMidpointAndReadTheSameValue) {
  // The open-sky receiver's 4 × 4 leaves: 24 inner edges, each a whole edge of the two leaves
  // beside it, so 24 of the 80 test points read their twin's; the rest cost their bounce rays.
  // Every point reads 0.5 exactly (StopsAndSaysSoWhereNothingIsMeasurable), so the one round
  // splits nothing.
  OpenSkyReceiver open;
  DisplayRefineOptions options;
  options.gather = test::plainGather();
  options.targetLeaves = 100;
  DisplayRefineStats stats;
  refineForDisplay(open.mesh, open.visibility, options, &stats);
  EXPECT_EQ(stats.testPoints, 80u);
  EXPECT_EQ(stats.testPointsAtVertices, 0u);
  EXPECT_EQ(stats.splits, 0u);
  EXPECT_EQ(stats.testPointsShared, 24u);
  EXPECT_EQ(stats.testPointRays, (80u - 24) * static_cast<std::uint64_t>(options.gather.bounceRays));
}

TEST(DisplayRefine, SameSeedSameMeshWhateverTheThreads) {
  const Scene scene = loadScene("small_occluder");
  auto run = [&](int threads) {
    RadiosityMesh mesh(scene);
    storeEmission(mesh);
    const Visibility visibility(scene);
    DisplayRefineOptions options;
    options.gather = test::plainGather();
    options.targetLeaves = 60;
    options.gather.threads = threads;
    std::vector<Rgb> b = refineForDisplay(mesh, visibility, options);
    return std::make_pair(mesh.leaves(), b);
  };
  EXPECT_EQ(run(1), run(2));
}

TEST(VertexGather, PrecisionPassAsksForTheRaysThatReachTheTarget) {
  // Luminance 1 (grey): a point with σ² = 0.01 (10 % error) wants (0.1/0.05)² = 4× the rays
  // for 5 %; σ² = 0.0009 (3 %) is precise enough; σ² = 1 wants 400×, capped at 16; a point of
  // luminance 0 with any noise wants the cap; one with none is left alone.
  const std::vector<GatherSample> first = {
      {Rgb::grey(1), 0.01}, {Rgb::grey(1), 0.0009}, {Rgb::grey(1), 1.0}, {Rgb{}, 1e-6}, {Rgb{}, 0}};
  EXPECT_EQ(precisionPassFactors(first, 0.05, 16, 100), (std::vector<int>{4, 0, 16, 16, 0}));
  // σ² just above the target: ⌈1.0000001⌉ = 2, the least a fresh estimate is worth.
  EXPECT_EQ(precisionPassFactors(std::vector<GatherSample>{{Rgb::grey(1), 0.0025 * 1.0000001}}, 0.05, 16, 100),
            (std::vector<int>{2}));
  // Off: no target, or no multiplier above 1.
  EXPECT_EQ(precisionPassFactors(first, 0, 16, 100), (std::vector<int>(5, 0)));
  EXPECT_EQ(precisionPassFactors(first, 0.05, 1, 100), (std::vector<int>(5, 0)));
}

TEST(VertexGather, PrecisionPassSpendsItsBudgetOnTheNoisiestFirst) {
  // Budget 2 × 5 points = 10 estimates' rays: the two luminance-0 points (infinitely noisy
  // relative to any target; ties by index) take 8 of them at the cap 4, then the 10 % point
  // wants 4 but 2 are left, so it gets 2; nothing is left for the 6 % point (wants 2).
  const std::vector<GatherSample> first = {
      {Rgb::grey(1), 0.0036}, {Rgb{}, 1e-6}, {Rgb::grey(1), 0.01}, {Rgb{}, 1e-6}, {Rgb::grey(1), 0.0001}};
  EXPECT_EQ(precisionPassFactors(first, 0.05, 4, 2), (std::vector<int>{0, 4, 2, 4, 0}));
}

TEST(VertexGather, NoisyVerticesAreGatheredAgainAfreshWithMoreRays) {
  // parallel_squares, direct light only (as in the Lambert test above), 8 shadow rays: the
  // receiver's vertices have a relative error of ~10 % (G varies by a factor ~2 over the
  // emitter), so asking for 0.1 % with room for all re-gathers each with 16 × 8 rays (the
  // most: any point whose estimated error is above 0.4 %, and an estimate from 4 blocks of 2
  // samples falls that far below a 10 % error with probability ~1e-5; at 1 % one vertex of 25
  // estimated its noise low enough for 11 × 8), and its value is the fresh estimate's: within
  // 4σ of Lambert's formula for 128 rays (σ bounded from G's range, as above). The emitter's
  // vertices (B = E, no noise) are not gathered again.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  splitTwice(mesh, 0);
  storeEmission(mesh);
  const Visibility visibility(scene);
  std::vector<Vec3> emitter;
  for (int k = 0; k < 4; ++k) emitter.push_back(scene.corner(scene.patches[1], k));
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 8;
  options.bounceRays = 0;
  // The plain next-event estimate: the ratio estimator is exact on this fully lit receiver
  // (DirectLightIsExactWhereFullyLit), so nothing would be noisy enough to gather again.
  options.ratioEstimator = false;
  options.relativeError = 0.001;
  options.maxRayFactor = 16;
  options.precisionBudget = 16;
  VertexGatherStats stats;
  const std::vector<Rgb> b = gatherVertexRadiosity(mesh, visibility, options, &stats);
  int receiverVertices = 0;
  for (std::size_t v = 0; v < b.size(); ++v) {
    const Vec3 x = vertexPosition(mesh, v);
    if (x.y() > 0.5) continue;
    ++receiverVertices;
    const double sigma = directLightSigma(x, 128);
    EXPECT_NEAR(b[v].r, 0.5 * pointToPolygonFormFactor(x, Vec3(0, 1, 0), emitter), 0.5 * (4 * sigma) + 1e-3)
        << "receiver vertex at " << x.transpose();
  }
  ASSERT_EQ(receiverVertices, 25);
  // The emitter's vertices cast no shadow rays (none of the emitter faces them); each
  // receiver vertex casts 8 then 16 × 8.
  EXPECT_EQ(stats.rays, 25u * (8u + 16u * 8u));
}

}  // namespace
}  // namespace radmesh

namespace radmesh {
namespace {

/// Two unit quads meeting along the z axis with their normals `foldDegrees` apart, one grey
/// material, a small emitter above: parsed from OBJ text (the reader shares the fold's two
/// vertices when the normals are within its 0.999 cosine).
Scene foldedQuads(double foldDegrees) {
  const double a = foldDegrees * std::numbers::pi / 180;
  std::ostringstream obj;
  obj << "mtllib m.mtl\n"
      << "v 0 0 0\nv 0 0 1\nv -1 0 1\nv -1 0 0\n"                                      // left quad, flat
      << "v " << std::cos(a) << ' ' << std::sin(a) << " 0\nv " << std::cos(a) << ' ' << std::sin(a) << " 1\n"  // right, tilted up
      << "v 0.2 2 0.2\nv 0.2 2 0.4\nv 0.4 2 0.4\nv 0.4 2 0.2\n"
      << "usemtl grey\nf 1 4 3 2\nf 1 2 6 5\nusemtl light\nf 7 8 9 10\n";
  std::istringstream in(obj.str());
  return parseObj(in, "folded.obj", [](const std::string&) {
    return std::make_unique<std::istringstream>("newmtl grey\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0 0 0\nKe 1 1 1\n");
  });
}

/// Bounce rays the vertex gather traced over every vertex (no shadow rays, no near hits).
std::uint64_t bounceRaysOverTheVertices(const Scene& scene, int bounceRays, int bounceFactor) {
  RadiosityMesh mesh(scene);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 0;
  options.bounceRays = bounceRays;
  options.vertexBounceFactor = bounceFactor;
  VertexGatherStats stats;
  gatherVertexRadiosity(mesh, visibility, options, &stats);
  return stats.vertexRays;
}

TEST(VertexGather, PlanesWithinFiveDegreesAreGatheredOnceAndSteeperFoldsPerPlane) {
  // A 2° fold (the reader shares its vertices): 6 quad vertices + 4 emitter vertices, each
  // gathered once, 8 bounce rays each. Before the 5° rule the fold's 2 vertices were gathered
  // once per plane (12 gathers). A 4° fold is not shared by the reader (its 0.999 cosine is
  // 2.56°): 8 vertices, each on one plane.
  const Scene slight = foldedQuads(2);
  ASSERT_EQ(slight.positions.size(), 10u) << "the reader shares the fold's vertices";
  EXPECT_EQ(bounceRaysOverTheVertices(slight, 8, 1), 10u * 8);
  const Scene steeper = foldedQuads(4);
  ASSERT_EQ(steeper.positions.size(), 12u);
  EXPECT_EQ(bounceRaysOverTheVertices(steeper, 8, 1), 12u * 8);
}

TEST(VertexGather, VerticesTraceTheBounceFactorTimesTheBounceRays) {
  EXPECT_EQ(bounceRaysOverTheVertices(foldedQuads(2), 8, 3), 10u * 8 * 3);
}

TEST(AdaptiveRays, TheFewestRaysThatReachTheTargetSplitByTheParts) {
  // Per-ray standard deviations s_d = 0.3, s_b = 0.4, luminance 1, target 10 %: V = 0.01,
  // n_d = 0.3·0.7/0.01 = 21, n_b = 0.4·0.7/0.01 = 28, and s_d²/n_d + s_b²/n_b = V.
  const AdaptiveRays n = adaptiveRays(0.09, 0.16, 1.0, 0.1, 16, 256, 256);
  EXPECT_EQ(n.light, 21);
  EXPECT_EQ(n.bounce, 28);
  EXPECT_NEAR(0.09 / n.light + 0.16 / n.bounce, 0.01, 1e-12);
  // A tighter target hits the caps; a noiseless point gets the least; a dark noisy one the most.
  const AdaptiveRays capped = adaptiveRays(0.09, 0.16, 1.0, 0.01, 16, 256, 128);
  EXPECT_EQ(capped.light, 256);
  EXPECT_EQ(capped.bounce, 128);
  const AdaptiveRays smooth = adaptiveRays(0, 0, 1.0, 0.05, 16, 256, 256);
  EXPECT_EQ(smooth.light, 16);
  EXPECT_EQ(smooth.bounce, 16);
  const AdaptiveRays dark = adaptiveRays(0.01, 0, 0.0, 0.05, 16, 256, 256);
  EXPECT_EQ(dark.light, 256);
  EXPECT_EQ(dark.bounce, 16);
}

TEST(VertexGather, CornerWeightsReproduceALinearFieldOnAQuad) {
  // Barycentric weights in the corner fan: Σ w_k c_k = p and Σ w_k = 1 for p inside, so any
  // linear field is reproduced exactly (to rounding).
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  const ElementId e = mesh.topElement(0);
  for (const Vec3& p : {Vec3(0.1, 0, 0.2), Vec3(0.9, 0, 0.8), Vec3(0.5, 0, 0.5), Vec3(0.7, 0, 0.05)}) {
    const CornerWeights w = cornerWeightsAt(mesh, e, p);
    Vec3 q = Vec3::Zero();
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(w.weight[k], 0);
      q += mesh.corner(e, w.corner[k]) * w.weight[k];
      sum += w.weight[k];
    }
    EXPECT_NEAR(sum, 1, 1e-12);
    EXPECT_LT((q - p).norm(), 1e-12) << p.transpose();
  }
}

TEST(VertexGather, NearHitsReadTheVerticesWhenAsked) {
  // perpendicular_squares under a sky of B_sky = 1, nothing emitting, every vertex's gathered
  // value set to 0.3. At x on the wall (ρ_w = 0.5) a bounce ray escapes (1) or hits the floor,
  // always a near hit at radius 2, which now reads the floor's corners: 0.3. So
  //   B(x) = ρ_w·(1 − F(x→floor) + 0.3·F(x→floor)),
  // and the near hits trace no rays of their own.
  const Scene scene = perpendicularSquaresUnderASky();
  const std::uint32_t floor = 0, wall = 1;
  RadiosityMesh mesh(scene);
  storeEmission(mesh);
  const Visibility visibility(scene);
  std::vector<Vec3> floorCorners;
  for (int k = 0; k < 4; ++k) floorCorners.push_back(scene.corner(scene.patches[floor], k));
  const Vec3 x(0, 0.25, 0.5);
  const double fFloor = pointToPolygonFormFactor(x, Vec3(1, 0, 0), floorCorners);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 0;
  options.bounceRays = 16384;
  options.nearHitRadius = 2;
  const std::vector<GatherSample> vertices(mesh.surface().n_vertices(), GatherSample{Rgb::grey(0.3), 0});
  PointGather gather(mesh, visibility, options);
  gather.readNearHitsFromVertices(vertices);
  std::uint64_t rays = 0;
  const GatherSample b = gather.radiosityAt(x, wall, 0, 0, rays);
  EXPECT_EQ(rays, static_cast<std::uint64_t>(options.bounceRays)) << "near hits read, they do not gather";
  // Each ray brings a value in [0.3, 1]: standard deviation ≤ 0.35, the mean's 0.35/√N for
  // independent rays (the strata only lower it); 4σ of ρ_w·H.
  EXPECT_NEAR(b.radiosity.r, 0.5 * (1 - fFloor + 0.3 * fFloor), 0.5 * 4 * 0.35 / std::sqrt(16384.0));

  // Closer than 0.02 × √(the floor's area) = 0.02 to the floor, a hit is a closed gap's: it
  // gathers where it lands (4 shadow + 4 bounce rays, none here but the bounce rays' own, as
  // nothing emits: the sky is reached through the bounce rays) rather than reading the corners.
  // At 0.01 above the floor, the rays that go down steeply land within 0.02 of x.
  std::uint64_t gapRays = 0;
  gather.radiosityAt(Vec3(0, 0.01, 0.5), wall, 0, 0, gapRays);
  EXPECT_GT(gapRays, static_cast<std::uint64_t>(options.bounceRays)) << "gap hits gather";
  EXPECT_LE(gapRays, static_cast<std::uint64_t>(options.bounceRays) * (1 + options.nearHitLightSamples + options.nearHitBounceRays));
}

TEST(IndirectReuse, TheRecordsHarmonicDistanceIsTheBounceRaysMeanInverseDistance) {
  // parallel_squares under a sky, the square above black: at x on the receiver, a cosine ray
  // hits the square (h = 1 above) at d = h/cosθ or escapes (1/d = 0), so
  //   E[1/d] = ∫_square (cosθ/π)(cosθ/h) dω = (1/(π h³)) ∫_square cos⁵θ dA,   cosθ = h/|y − x|,
  // by the midpoint rule (its error bounded by the change from halving the cells), and the
  // record's harmonicDistance is 1/E[1/d]. Each ray's 1/d lies in [0, 1/h], so its standard
  // deviation is at most 1/(2h) and the mean's 1/(2h√N) for independent rays (the strata only
  // lower it): 4σ.
  const Scene scene = parallelSquaresUnderASky(true);
  RadiosityMesh mesh(scene);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.lightSamples = 0;
  options.bounceRays = 16384;
  const Vec3 x(0.3, 0, 0.6);
  auto meanInverse = [&](int n) {
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec3 y((i + 0.5) / n, 1, (j + 0.5) / n);
        const double c = 1 / (y - x).norm();  // cosθ with h = 1
        sum += std::pow(c, 5);
      }
    return sum / (static_cast<double>(n) * n) / std::numbers::pi;
  };
  const double fine = meanInverse(400), quadrature = std::abs(fine - meanInverse(200));
  IndirectRecord record;
  std::uint64_t rays = 0;
  PointGather(mesh, visibility, options).radiosityAt(x, 0, 0, 0, 0, options.bounceRays, rays, &record);
  ASSERT_GT(record.harmonicDistance, 0);
  EXPECT_NEAR(1 / record.harmonicDistance, fine, 4 * 0.5 / std::sqrt(16384.0) + quadrature);
  // The record's irradiance is the bounce rays' H: the sky's 1 over the escaped fraction.
  const std::vector<Vec3> square{Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 1, 1)};
  const double f = pointToPolygonFormFactor(x, Vec3(0, 1, 0), square);
  EXPECT_NEAR(record.irradiance.r, 1 - f, 4 * 0.5 / std::sqrt(16384.0));

  // Without the square every ray escapes: infinitely far.
  const Scene open = parallelSquaresUnderASky(false);
  RadiosityMesh openMesh(open);
  storeEmission(openMesh);
  const Visibility openVisibility(open);
  PointGather(openMesh, openVisibility, options).radiosityAt(x, 0, 0, 0, 0, 64, rays, &record);
  EXPECT_TRUE(std::isinf(record.harmonicDistance));
}

TEST(IndirectReuse, AFaceNarrowerThanItsCornersRadiusTakesTheirIndirectLightAndTracesNoBounceRays) {
  // perpendicular_squares under a sky, nothing emitting. Every vertex record says H = 0.4 at
  // harmonic distance 1. A floor leaf of width w (its diagonal) qualifies for radius r when
  // w ≤ r·1 at each corner: then B = ρ·0.4 exactly at any point of it, with no rays (no
  // emitter: no shadow rays either); otherwise it is gathered (the bounce rays' count).
  const Scene scene = perpendicularSquaresUnderASky();
  RadiosityMesh mesh(scene);
  splitTwice(mesh, 0);  // the floor in 4 × 4 leaves of side 0.25: diagonal 0.354
  storeEmission(mesh);
  const Visibility visibility(scene);
  const VertexGatherOptions options = test::plainGather();
  std::vector<IndirectRecord> records(mesh.surface().n_vertices(), IndirectRecord{Rgb::grey(0.4), 0, 1.0, Vec3(0, 1, 0), true});
  // A leaf away from the wall, and one with a corner on the wall's edge (x = 0), whose corner
  // vertex lies on both planes: its record says nothing (harmonic distance 0).
  ElementId inner = 0, edge = 0;
  for (ElementId e : mesh.leaves()) {
    if (mesh.patch(e) != 0) continue;
    double lowX = 1;
    for (int k = 0; k < mesh.cornerCount(e); ++k) lowX = std::min(lowX, mesh.corner(e, k).x());
    if (lowX > 0.4) inner = e;
    if (lowX < 1e-9) edge = e;
  }
  ASSERT_NE(inner, 0u);
  ASSERT_NE(edge, 0u);
  for (int k = 0; k < mesh.cornerCount(edge); ++k)
    if (mesh.corner(edge, k).x() < 1e-9) records[static_cast<std::size_t>(mesh.cornerVertex(edge, k))].harmonicDistance = 0;

  PointGather gather(mesh, visibility, options);
  gather.reuseIndirectFromVertices(records, 0.5);
  EXPECT_TRUE(gather.reusesIndirectOn(inner));
  EXPECT_FALSE(gather.reusesIndirectOn(edge)) << "a corner on two planes has no record";
  std::uint64_t rays = 0;
  const GatherSample b = gather.radiosityOnLeaf(mesh.centroid(inner), inner, 0, 0, 64, 64, 0, rays);
  EXPECT_EQ(rays, 0u);
  EXPECT_DOUBLE_EQ(b.radiosity.r, 0.5 * 0.4);
  gather.radiosityOnLeaf(mesh.centroid(edge), edge, 0, 0, 64, 64, 0, rays);
  EXPECT_EQ(rays, 64u) << "gathered in full: its bounce rays";

  gather.reuseIndirectFromVertices(records, 0.3);  // below the diagonal 0.354
  EXPECT_FALSE(gather.reusesIndirectOn(inner));
}

TEST(IndirectReuse, VerticesBesideGatheredOnesUnderAnOpenSkyTakeTheirIndirectLight) {
  // parallel_squares' receiver alone under a sky of B_sky = 1, nothing emitting: every bounce
  // ray escapes, so every measured record says H = 1 at an infinite harmonic distance, and
  // every vertex may interpolate. The greedy choice gathers no two neighbours in full, so of
  // the 5 × 5 vertices (4-connected: quads) at most 13 (a chessboard's share, rounded up)
  // trace bounce rays, and every vertex shows ρ·1 = 0.5 exactly. (The removed square's four
  // corners stay in the mesh, on no face: not gathered.)
  OpenSkyReceiver open;
  const RadiosityMesh& mesh = open.mesh;
  const Visibility& visibility = open.visibility;
  VertexGatherOptions options = test::plainGather();
  options.indirectReuse = 0.25;
  std::vector<std::uint32_t> all;
  for (auto v : mesh.surface().vertices())
    if (!mesh.surface().is_isolated(v)) all.push_back(static_cast<std::uint32_t>(v.idx()));
  ASSERT_EQ(all.size(), 25u);
  const std::size_t n = mesh.surface().n_vertices();
  std::vector<GatherSample> values(n);
  std::vector<IndirectRecord> records(n);
  std::uint64_t rays = 0;
  const PointGather gather(mesh, visibility, options);
  gatherVertices(mesh, gather, options, all, values, rays, nullptr, records);
  const auto full = static_cast<std::uint64_t>(options.bounceRays);
  EXPECT_EQ(rays % full, 0u);
  EXPECT_LE(rays, 13 * full);
  std::size_t interpolated = 0;
  for (std::uint32_t v : all) {
    EXPECT_DOUBLE_EQ(values[v].radiosity.r, 0.5) << "vertex " << v;
    interpolated += !records[v].measured;
  }
  EXPECT_EQ(interpolated, all.size() - rays / full);

  // Off, every vertex gathers.
  options.indirectReuse = 0;
  rays = 0;
  gatherVertices(mesh, PointGather(mesh, visibility, options), options, all, values, rays, nullptr, records);
  EXPECT_EQ(rays, all.size() * full);
}

TEST(IndirectReuse, VerticesBesideAnEdgeAreGatheredInFull) {
  // perpendicular_squares under a sky: a vertex on the floor-wall edge either lies on both
  // planes (no record to give) or is one square's own (half its bounce rays hit the other
  // square right beside it, so its harmonic distance is far below the 0.25 spacing), so its
  // neighbours may not interpolate from it and are gathered in full; a measured record is what
  // a full gather leaves.
  const Scene scene = perpendicularSquaresUnderASky();
  RadiosityMesh mesh(scene);
  splitTwice(mesh, 0);
  splitTwice(mesh, 1);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.indirectReuse = 0.25;
  const SurfaceMesh& surface = mesh.surface();
  const std::size_t n = surface.n_vertices();
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  std::vector<GatherSample> values(n);
  std::vector<IndirectRecord> records(n);
  std::uint64_t rays = 0;
  gatherVertices(mesh, PointGather(mesh, visibility, options), options, all, values, rays, nullptr, records);
  std::size_t besideEdge = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 x = vertexPosition(mesh, v);
    if (x.x() < 1e-9 && x.y() < 1e-9) {
      EXPECT_LT(records[v].harmonicDistance, 0.01) << "an edge vertex's light changes within its spacing";
      continue;
    }
    bool touchesEdge = false;
    for (auto u : surface.vv_range(surface.vertex_handle(static_cast<unsigned>(v)))) {
      const Vec3 y = vertexPosition(mesh, static_cast<std::size_t>(u.idx()));
      touchesEdge |= y.x() < 1e-9 && y.y() < 1e-9;
    }
    if (!touchesEdge) continue;
    ++besideEdge;
    EXPECT_TRUE(records[v].measured) << "vertex " << v << " at " << x.transpose();
  }
  EXPECT_GE(besideEdge, 8u);  // 4 on each square beside the edge's 5 vertices
}

TEST(IndirectReuse, SameSeedSameValuesWhateverTheThreads) {
  // Which vertices interpolate depends on their order only, and they are interpolated after
  // every full gather: the values do not depend on the threads (the fit included). The
  // Cornell box in 16 leaves per patch, at radius 1 so that both the vertices and the fit's
  // faces reuse (fewer rays than without).
  const Scene scene = loadScene("cornell_box");
  RadiosityMesh mesh(scene);
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) splitTwice(mesh, p);
  storeEmission(mesh);
  const Visibility visibility(scene);
  VertexGatherOptions options = test::plainGather();
  options.fitPointsPerFace = 4;
  VertexGatherStats off, stats;
  gatherVertexRadiosity(mesh, visibility, options, &off);
  options.indirectReuse = 1;
  options.threads = 1;
  const std::vector<Rgb> one = gatherVertexRadiosity(mesh, visibility, options, &stats);
  EXPECT_LT(stats.vertexRays, off.vertexRays);
  EXPECT_LT(stats.fitPointRays, off.fitPointRays);
  options.threads = 2;
  const std::vector<Rgb> two = gatherVertexRadiosity(mesh, visibility, options);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t v = 0; v < one.size(); ++v) EXPECT_EQ(one[v], two[v]) << "vertex " << v;
}

TEST(IndirectReuse, TheDisplayRefinementsTestPointsReuseToo) {
  // The receiver alone under an open sky (every R infinite): with the caching on, a leaf's test
  // points take the indirect light from its corners, and with nothing emitting they trace no
  // ray at all; off, each traces its bounce rays. Either way nothing is split (the field is
  // exact).
  for (double reuse : {0.0, 0.25}) {
    OpenSkyReceiver open;
    RadiosityMesh& mesh = open.mesh;
    const Visibility& visibility = open.visibility;
    DisplayRefineOptions options;
    options.gather = test::plainGather();
    options.gather.indirectReuse = reuse;
    options.targetLeaves = 100;
    DisplayRefineStats stats;
    refineForDisplay(mesh, visibility, options, &stats);
    EXPECT_EQ(stats.splits, 0u);
    if (reuse > 0)
      EXPECT_EQ(stats.testPointRays, 0u);
    else
      EXPECT_GT(stats.testPointRays, 0u);
  }
}

}  // namespace
}  // namespace radmesh
