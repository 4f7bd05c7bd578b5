// Tests of the path-traced reference and of the mesh error metrics against closed forms.
#include "eval/reference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eval/error.h"
#include "eval/reference_cache.h"
#include "formfactor/formfactor.h"
#include "scene/obj_reader.h"
#include "solver/hierarchical_mc.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

TEST(StratifiedProbes, CoverEveryPatchAndSumToItsArea) {
  const Scene scene = loadScene("cornell_box");
  const auto probes = stratifiedProbes(scene, 5000, 16, 1);
  std::vector<double> area(scene.patches.size(), 0.0);
  std::vector<int> count(scene.patches.size(), 0);
  for (const Probe& p : probes) {
    area[p.patch] += p.area;
    ++count[p.patch];
    // Each probe lies on its patch's plane.
    const Patch& patch = scene.patches[p.patch];
    EXPECT_NEAR(patch.normal.dot(p.point - scene.corner(patch, 0)), 0.0, 1e-9 * 1000);
  }
  for (std::size_t p = 0; p < scene.patches.size(); ++p) {
    EXPECT_GE(count[p], 16);
    EXPECT_NEAR(area[p], scene.patches[p].area, 1e-9 * scene.patches[p].area);
  }
}

TEST(StratifiedProbes, ManyPatchesLowerThePerPatchFloorSoTheProbesStayNearTheTotal) {
  // The Cornell box's 24 patches: the floor takes 24 × 16 = 384 probes of the 2000, and holds;
  // so does a floor that takes up to twice the total (24 × 64 = 1536 ≤ 2 × 800).
  const Scene box = loadScene("cornell_box");
  EXPECT_EQ(effectiveMinProbesPerPatch(box, 2000, 16), 16);
  EXPECT_EQ(effectiveMinProbesPerPatch(box, 800, 64), 64);
  // 700 patches: the floor alone would take 11 200 probes, over twice the total, so it falls to
  // total / patches (at least 4).
  Scene many = box;
  many.patches.resize(700, box.patches[0]);
  EXPECT_EQ(effectiveMinProbesPerPatch(many, 2000, 16), 4);  // 2000 / 700 = 2, raised to 4
  EXPECT_EQ(effectiveMinProbesPerPatch(many, 5000, 16), 7);  // 5000 / 700
  EXPECT_EQ(effectiveMinProbesPerPatch(many, 6000, 16), 16); // 11 200 <= 2 × 6000: kept
  EXPECT_EQ(effectiveMinProbesPerPatch(many, 2000, 1), 1);   // a floor asked below 4 is kept
  // With the floor at 16 the 700 patches would take at least 700 × 16 = 11200 probes; at 4 the
  // probes are the area shares (about 2000) plus at most 4 on each smaller patch.
  const auto probes = stratifiedProbes(many, 2000, 16, 1);
  EXPECT_LE(probes.size(), 2000u + 700u * 4u + 700u * 2u);  // + rounding up to a square grid each
  std::vector<int> count(many.patches.size(), 0);
  for (const Probe& p : probes) ++count[p.patch];
  for (int c : count) EXPECT_GE(c, 4);
}

TEST(Reference, FurnaceIsTwoEverywhere) {
  // Closed cube, ρ = 0.5, E = 1 everywhere: B = E/(1−ρ) = 2 at every point. The estimator is
  // unbiased (Russian roulette included), so each probe is within a few standard errors of 2;
  // with ~100 probes a 5σ bound fails with probability < 1e-4 for an unbiased estimator.
  const Scene scene = loadScene("furnace_cube");
  const Visibility visibility(scene);
  ReferenceOptions o;
  o.probes = 96;
  o.minProbesPerPatch = 16;
  o.pathsPerProbe = 400;
  const Reference ref = computeReference(scene, visibility, o);
  ASSERT_EQ(ref.probes.size(), 96u);
  double sum = 0, varianceOfMean = 0;
  for (std::size_t k = 0; k < ref.probes.size(); ++k) {
    EXPECT_NEAR(ref.radiosity[k].r, 2.0, 5 * ref.standardError[k].r + 1e-12) << "probe " << k;
    sum += ref.radiosity[k].r;
    varianceOfMean += ref.standardError[k].r * ref.standardError[k].r;
  }
  const double n = static_cast<double>(ref.probes.size());
  EXPECT_NEAR(sum / n, 2.0, 5 * std::sqrt(varianceOfMean) / n);
  EXPECT_GT(ref.standardError[0].r, 0.0);  // it is a Monte Carlo estimate
}

TEST(Reference, ParallelSquaresMatchLambertAtEveryProbe) {
  // Black emitter (E = 1) facing a ρ = 0.5 receiver: B(x) = ρ·E·F(x → emitter), with F from
  // Lambert's closed form, independently of the path tracer. Only direct light reaches x
  // (the emitter reflects nothing), so NEE alone is exact up to its own noise.
  const Scene scene = loadScene("parallel_squares");
  const Visibility visibility(scene);
  ReferenceOptions o;
  o.probes = 64;
  o.pathsPerProbe = 256;
  const Reference ref = computeReference(scene, visibility, o);
  int checked = 0;
  for (std::size_t k = 0; k < ref.probes.size(); ++k) {
    const Patch& patch = scene.patches[ref.probes[k].patch];
    if (scene.materials[patch.material].isEmitter()) continue;
    const std::uint32_t emitterIndex = ref.probes[k].patch == 0 ? 1 : 0;
    const Patch& emitter = scene.patches[emitterIndex];
    std::vector<Vec3> polygon;
    for (int c = 0; c < emitter.cornerCount; ++c) polygon.push_back(scene.corner(emitter, c));
    const double expected = 0.5 * pointToPolygonFormFactor(ref.probes[k].point, patch.normal, polygon);
    EXPECT_NEAR(ref.radiosity[k].r, expected, 5 * ref.standardError[k].r + 1e-9) << "probe " << k;
    ++checked;
  }
  EXPECT_GE(checked, 16);
}

TEST(Reference, SameSeedSameResultForAnyThreadCount) {
  const Scene scene = loadScene("cornell_box");
  const Visibility visibility(scene);
  ReferenceOptions o;
  o.probes = 500;
  o.pathsPerProbe = 8;
  o.threads = 1;
  const Reference one = computeReference(scene, visibility, o);
  o.threads = 2;
  const Reference two = computeReference(scene, visibility, o);
  ASSERT_EQ(one.probes.size(), two.probes.size());
  for (std::size_t k = 0; k < one.probes.size(); ++k) EXPECT_EQ(one.radiosity[k], two.radiosity[k]);
}

TEST(Reference, AutomaticPathsShareOneBudgetOverTheProbesAndAreKeyedAsTraced) {
  // kReferencePathBudget = 2000 × 65536 paths over the probes, within [512, 65536] each.
  EXPECT_EQ(automaticPathsPerProbe(2000), 65536);
  EXPECT_EQ(automaticPathsPerProbe(1), 65536);
  EXPECT_EQ(automaticPathsPerProbe(4000), 32768);
  EXPECT_EQ(automaticPathsPerProbe(1000000), 512);
  EXPECT_EQ(resolvedPathsPerProbe(ReferenceOptions{.pathsPerProbe = 77}, 4000), 77);
  // An automatic reference is traced with, and keyed by, the count it resolves to: the same
  // entry as asking for that count, another than any other count.
  const Scene scene = loadScene("furnace_cube");
  const Visibility visibility(scene);
  ReferenceOptions o;
  o.probes = 40;
  o.minProbesPerPatch = 4;
  o.pathsPerProbe = 0;
  const std::size_t probes = stratifiedProbes(scene, o.probes, o.minProbesPerPatch, o.seed).size();
  ReferenceOptions resolved = o;
  resolved.pathsPerProbe = automaticPathsPerProbe(probes);
  EXPECT_EQ(referenceKey(scene, o), referenceKey(scene, resolved));
  resolved.pathsPerProbe /= 2;
  EXPECT_NE(referenceKey(scene, o), referenceKey(scene, resolved));
  o.pathsPerProbe = 8;  // a quick trace: the count it reports is the one it traced
  EXPECT_EQ(computeReference(scene, visibility, o).pathsPerProbe, 8);
}

TEST(MeshError, GouraudReproducesVertexValues) {
  const Scene scene = loadScene("furnace_cube");
  const Visibility visibility(scene);
  RadiosityMesh mesh(scene);
  SolverOptions so;
  so.oracle = PowerOracle{};
  so.maxDepth = 1;
  so.monteCarlo.averagingIterations = 0;
  solveHierarchicalMonteCarlo(mesh, visibility, so);
  const ExportMesh exported = mesh.toExportMesh();
  // At a vertex of a leaf, the Gouraud value is that vertex's value.
  for (ElementId leaf : mesh.leaves())
    for (auto v : mesh.surface().fv_range(mesh.face(leaf))) {
      const auto& p = mesh.surface().point(v);
      const Rgb g = gouraudRadiosity(mesh, exported, leaf, Vec3(p[0], p[1], p[2]));
      EXPECT_NEAR(g.r, exported.vertexRadiosity[v.idx()].r, 1e-12);
    }
}

TEST(MeshError, MetricsOfAHandBuiltCaseAreExact) {
  // Receiver of parallel_squares, unsplit, stored radiosity 1.1 everywhere; reference probes
  // say 1.0 with standard error 0.05. Then flat and Gouraud (constant vertex values) both have
  // relative L2 = |1.1 − 1| / 1 = 0.1, the 95th percentile of |ΔL|/mean L is 0.1, and the
  // reference noise is 0.05. Probes on the emitter are left out, whatever their values.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  const std::uint32_t receiver = scene.materials[scene.patches[0].material].isEmitter() ? 1 : 0;
  std::vector<Rgb> radiosity(mesh.elementCount(), Rgb::grey(7));
  radiosity[receiver] = Rgb::grey(1.1);
  mesh.storeRadiosity(radiosity);
  Reference ref;
  for (const Probe& p : stratifiedProbes(scene, 32, 16, 3)) {
    ref.probes.push_back(p);
    const bool onReceiver = p.patch == receiver;
    ref.radiosity.push_back(Rgb::grey(onReceiver ? 1.0 : 1000.0));
    ref.standardError.push_back(Rgb::grey(onReceiver ? 0.05 : 1e6));
  }
  ExportMesh exported = mesh.toExportMesh();
  const MeshError e = meshError(mesh, exported, ref);
  EXPECT_NEAR(e.flat.relativeL2Luminance, 0.1, 1e-12);
  EXPECT_NEAR(e.gouraud.relativeL2Luminance, 0.1, 1e-12);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.flat.relativeL2[c], 0.1, 1e-12);
  EXPECT_NEAR(e.flat.percentile95, 0.1, 1e-12);
  EXPECT_NEAR(e.referenceNoise, 0.05, 1e-12);
}

}  // namespace
}  // namespace radmesh
