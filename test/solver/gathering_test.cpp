// Tests of the gathering (Hanrahan-style) solver: furnace and energy balance bracketed by the
// sampled form factors, a closed-form form factor, determinism across threads, refinement
// limits, where refinement goes.
#include "solver/gathering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "scene/obj_reader.h"
#include "solved.h"

namespace radmesh {
namespace {

using test::loadScene;
using test::Solved;

std::unique_ptr<Solved> solveByGathering(const std::string& name, const SolverOptions& options) {
  return test::solve(name, test::Solver::Gather, options);
}

/// Per leaf: the sum of F over the links whose receiver is the leaf or an ancestor (what the
/// leaf gathers from a uniform B = 1), and the weight c_l = Σ A_r F_rs / A_s over the links whose
/// source s is the leaf or an ancestor (the fraction of the leaf's power others gather).
struct LinkSums {
  std::vector<double> rowSum, columnWeight;  // indexed by element id, leaves meaningful
};
LinkSums linkSums(const Solved& s) {
  const RadiosityMesh& mesh = *s.mesh;
  LinkSums sums{std::vector<double>(mesh.elementCount()), std::vector<double>(mesh.elementCount())};
  std::vector<double> row(mesh.elementCount()), column(mesh.elementCount());
  for (const GatherLink& l : s.links) {
    row[l.receiver] += l.formFactor;
    column[l.source] += mesh.area(l.receiver) * l.formFactor / mesh.area(l.source);
  }
  // Parents have smaller ids: one pass in id order accumulates along the path.
  for (ElementId e = 0; e < mesh.elementCount(); ++e) {
    const ElementId p = mesh.parent(e);
    sums.rowSum[e] = row[e] + (p == kNoElement ? 0.0 : sums.rowSum[p]);
    sums.columnWeight[e] = column[e] + (p == kNoElement ? 0.0 : sums.columnWeight[p]);
  }
  return sums;
}

TEST(Gathering, FurnaceIsTwoWithinTheFormFactorError) {
  // Closed unit cube, ρ = 0.5, E = 1 everywhere: exactly B = E/(1−ρ) = 2 if every leaf's
  // gathered form factors summed to 1. The solver's B solves B = E + ρ·K·B with the sampled
  // F, whose row sums S_l are not exactly 1: the kernel 1/r² along the 12 shared edges has
  // INFINITE variance (∫ r⁻⁴ over the 3-D neighbourhood of the edge diverges), so no CLT
  // bound on S exists; more samples and refinement toward the edges shrink it. What is exact:
  // K is positive and (K B)_l ≤ S_l · B_max (sources are area averages of leaves), so
  //   1 + ρ S_l B_min ≤ B_l ≤ 1 + ρ S_l B_max,  B_max ≤ 1/(1 − ρ S_max),  B_min ≥ 1/(1 − ρ S_min),
  // up to the Jacobi stopping error: |ΔB| ≤ 1e-4 B_max at the end, and the contraction q = ρ S_max
  // (infinity norm) leaves at most 1e-4 B_max q/(1 − q) still to move; the slack below is
  // 1e-4 B_max (1 + q/(1 − q)) = 1e-4 B_max/(1 − q), twice that for rounding headroom.
  // (A few tiny edge-pair leaves reach S_l ≈ 1.9: the heavy tail; their bounds stay exact.)
  SolverOptions o;
  o.oracle = MiOracle{};
  o.epsilon = 1e-4;
  o.maxDepth = 4;
  o.kernelSamples = 16;
  const auto s = solveByGathering("furnace_cube", o);
  EXPECT_GT(s->mesh->leafCount(), 6u);
  const LinkSums sums = linkSums(*s);
  double sMin = 1e9, sMax = 0, bMin = 1e9, bMax = 0, sumAB = 0;
  for (ElementId e : s->mesh->leaves()) {
    sMin = std::min(sMin, sums.rowSum[e]);
    sMax = std::max(sMax, sums.rowSum[e]);
    bMin = std::min(bMin, s->solution.radiosity[e].r);
    bMax = std::max(bMax, s->solution.radiosity[e].r);
    sumAB += s->mesh->area(e) * s->solution.radiosity[e].r;
  }
  const double q = 0.5 * sMax;
  ASSERT_LT(q, 1.0);  // the bounds below hold (and Jacobi converges)
  const double slack = 2e-4 * bMax / (1 - q);
  RecordProperty("row_sum_min", std::to_string(sMin));
  RecordProperty("row_sum_max", std::to_string(sMax));
  EXPECT_LE(bMax, 1.0 / (1.0 - 0.5 * sMax) + slack);
  EXPECT_GE(bMin, 1.0 / (1.0 - 0.5 * sMin) - slack);
  for (ElementId e : s->mesh->leaves()) {
    const double b = s->solution.radiosity[e].r;
    EXPECT_LE(b, 1.0 + 0.5 * sums.rowSum[e] * bMax + slack) << "leaf " << e;
    EXPECT_GE(b, 1.0 + 0.5 * sums.rowSum[e] * bMin - slack) << "leaf " << e;
  }
  // Grey scene: all channels equal.
  for (ElementId e : s->mesh->leaves()) EXPECT_EQ(s->solution.radiosity[e].r, s->solution.radiosity[e].g);
  // Gross-error catch (a missing A_j, a lost link or level): the area-weighted mean row sum is
  // an unbiased estimate of 1; with the heavy tail it lands within a few % (seen: −1 %), so
  // 10 % flags a bug, not noise. The mean B follows: B = 1/(1 − ρ S) moves by ≈ 2·ΔS relative.
  double meanRow = 0;
  for (ElementId e : s->mesh->leaves()) meanRow += s->mesh->area(e) * sums.rowSum[e] / 6.0;
  EXPECT_NEAR(meanRow, 1.0, 0.10);
  EXPECT_NEAR(sumAB / 6.0, 2.0, 2.0 * 2 * 0.10);
}

TEST(Gathering, ParallelSquaresReceiveRhoTimesFormFactor) {
  // Unit squares at distance 1, emitter E = 1 black, receiver ρ = 0.5: B_r = ρ·E·F,
  // F = 0.199825 (FACTS.md). No refinement: one link, F = the mean of Lambert's F(x_k → square)
  // over N stratified receiver points (solver: InteractionSampler::sampleFormFactor), each in
  // [0.1380, 0.2394565] (receiver corner, centre) — inside the range the bound below uses, that
  // of the BOUNDED kernel G ∈ [1/(9π), 1/π] scaled by A_j = 1 (corner-to-opposite-corner: d² = 3,
  // cos = 1/√3 on both sides; centre to centre: 1/π). Popoviciu: Var ≤ (max − min)²/4;
  // Latin hypercube sampling has variance ≤ N/(N−1) times the independent one (Owen 1997).
  // So σ(F) ≤ sqrt(N/(N−1)) · (Gmax − Gmin)/(2 sqrt N) = 0.0080 for N = 256; 5σ.
  SolverOptions o;
  o.oracle = MiOracle{};
  o.maxDepth = 0;
  o.kernelSamples = 256;
  const auto s = solveByGathering("parallel_squares", o);
  ASSERT_EQ(s->mesh->leafCount(), 2u);
  const double n = o.kernelSamples;
  const double range = 1.0 / std::numbers::pi - 1.0 / (9.0 * std::numbers::pi);
  const double sigmaF = std::sqrt(n / (n - 1)) * range / (2.0 * std::sqrt(n));
  EXPECT_NEAR(s->solution.radiosity[0].r, 0.5 * 0.199825, 0.5 * 5 * sigmaF);  // receiver is patch 0
  EXPECT_DOUBLE_EQ(s->solution.radiosity[1].r, 1.0);                          // black emitter: B = E
  // Each square gathers from the other (the black emitter's link carries F but ρ = 0), and
  // both links saw the same geometry: F_01 = F_10 for equal areas, up to their own noise.
  ASSERT_EQ(s->links.size(), 2u);
  EXPECT_NEAR(s->links[0].formFactor, s->links[1].formFactor, 2 * 5 * sigmaF);
}

TEST(Gathering, ClosedCubeEnergyBalance) {
  // Closed cube, ρ = 0.5, only the ceiling emits Φ = 1. Summing B = E + ρ K B over the leaves
  // by area gives the exact identity T = Σ A B = Φ + ρ Σ_l A_l B_l c_l, with c_l the column
  // weight (linkSums): what the solver computed must satisfy it up to the Jacobi stopping
  // error (|ΔB_l| ≤ 1e-4·B_l ≤ 1e-4·B_max per leaf, times the area 6, ≤ 6e-4·B_max·(1 + q/(1 − q))).
  // With reciprocity c_l ≈ 1 and T = Φ/(1 − ρ) = 2; the sampled c̄ (A·B-weighted) is 1 up to the
  // form-factor error, and T = Φ/(1 − ρ c̄) brackets it: |T − 2| ≈ 4 |c̄ − 1|.
  SolverOptions o;
  o.oracle = MiOracle{};
  o.epsilon = 1e-4;
  o.kernelSamples = 16;
  const auto s = solveByGathering("closed_cube_lit", o);
  const LinkSums sums = linkSums(*s);
  double total = 0, weighted = 0, bMax = 0;
  for (ElementId e : s->mesh->leaves()) {
    const double ab = s->mesh->area(e) * s->solution.radiosity[e].r;
    total += ab;
    weighted += ab * sums.columnWeight[e];
    bMax = std::max(bMax, s->solution.radiosity[e].r);
  }
  EXPECT_NEAR(total, 1.0 + 0.5 * weighted, 6 * 2e-4 * bMax);
  const double cMean = weighted / total;
  EXPECT_NEAR(total, 1.0 / (1.0 - 0.5 * cMean), 6 * 2e-4 * bMax / (1 - 0.5 * cMean));
  // Gross-error catch as in the furnace: c̄ within 5 % of 1, so T within ≈ 20 %... of 2.
  EXPECT_NEAR(cMean, 1.0, 0.05);
  EXPECT_NEAR(total, 2.0, 4 * 0.05 * 1.1);
}

TEST(Gathering, SameResultForAnyThreadCount) {
  SolverOptions o;
  o.oracle = MiOracle{};
  o.epsilon = 1e-4;
  o.maxDepth = 6;
  o.threads = 1;
  const auto one = solveByGathering("cornell_box", o);
  o.threads = 2;
  const auto two = solveByGathering("cornell_box", o);
  ASSERT_GT(one->mesh->leafCount(), one->mesh->patchCount());
  ASSERT_EQ(one->mesh->elementCount(), two->mesh->elementCount());
  ASSERT_EQ(one->links.size(), two->links.size());
  for (std::size_t k = 0; k < one->links.size(); ++k) {
    EXPECT_EQ(one->links[k].receiver, two->links[k].receiver);
    EXPECT_EQ(one->links[k].source, two->links[k].source);
    EXPECT_EQ(one->links[k].formFactor, two->links[k].formFactor);  // bitwise
  }
  for (ElementId e = 0; e < one->mesh->elementCount(); ++e) {
    ASSERT_EQ(one->mesh->parent(e), two->mesh->parent(e));
    EXPECT_EQ(one->solution.radiosity[e].r, two->solution.radiosity[e].r);
    EXPECT_EQ(one->solution.radiosity[e].g, two->solution.radiosity[e].g);
    EXPECT_EQ(one->solution.radiosity[e].b, two->solution.radiosity[e].b);
  }
  EXPECT_EQ(one->solution.stats.iterations, two->solution.stats.iterations);
  EXPECT_EQ(one->solution.stats.oracleShadowRays, two->solution.stats.oracleShadowRays);
}

TEST(Gathering, RefinementRespectsMinAreaAndMaxDepth) {
  SolverOptions o;
  o.oracle = SmoothOracle{};  // refines along shared edges down to the limits
  o.epsilon = 1e-4;
  o.kernelSamples = 8;
  o.maxDepth = 3;
  o.minArea = 1e-3;
  const auto s = solveByGathering("cornell_box", o);
  const RadiosityMesh& mesh = *s->mesh;
  const double minArea = o.minArea * s->scene.totalArea();
  int deepest = 0;
  for (ElementId e = 0; e < mesh.elementCount(); ++e) {
    EXPECT_LE(mesh.depth(e), o.maxDepth);
    deepest = std::max(deepest, mesh.depth(e));
    // A split element's children are at least the minimum area (relative to the scene's).
    if (!mesh.isLeaf(e)) {
      EXPECT_GE(mesh.area(e) * 0.25, minArea) << "element " << e;
    }
  }
  EXPECT_GT(mesh.leafCount(), mesh.patchCount());
  EXPECT_EQ(deepest, o.maxDepth);  // the limit was reached somewhere, so it was what stopped it
  // Counters add up: every evaluation costs N rays for the oracle's samples, and an accepted
  // one N more for its form factor's fresh samples; every kept link was accepted once (a link
  // with no transport and no error is dropped, so kept ≤ accepted ≤ evaluations), and one
  // spread over its source's parts re-casts its N form-factor rays. Splits make 3 leaves each.
  const SolverStats& st = s->solution.stats;
  const auto n = static_cast<std::uint64_t>(o.kernelSamples);
  const std::uint64_t spreadRays = n * st.linksSpreadOverSourceParts;
  EXPECT_LE(st.linksSpreadOverSourceParts, st.linksAccepted);
  EXPECT_GE(st.oracleShadowRays, n * (st.oracleEvaluations + st.linksAccepted) + spreadRays);
  EXPECT_LE(st.oracleShadowRays, 2 * n * st.oracleEvaluations + spreadRays);
  EXPECT_EQ(st.oracleShadowRays % n, 0u);
  EXPECT_EQ(st.leaves, mesh.patchCount() + 3 * st.splits);
  EXPECT_EQ(st.links, s->links.size());
  EXPECT_EQ(st.radiosityRays, 0u);

  o.maxDepth = 0;  // no refinement at all
  const auto flat = solveByGathering("cornell_box", o);
  EXPECT_EQ(flat->mesh->leafCount(), flat->mesh->patchCount());
  EXPECT_EQ(flat->solution.stats.splits, 0u);
}

TEST(Gathering, RefinesTowardTheEdgesOfTheLitCube) {
  // In the closed cube the kernel varies only near the shared edges (1/r² there) and near the
  // light: the MI oracle must put its smallest leaves against the patch boundaries. Mean depth
  // of the leaves whose centroid is within 0.1 of their face's boundary versus the others.
  SolverOptions o;
  o.oracle = MiOracle{};
  o.epsilon = 1e-5;
  o.kernelSamples = 10;
  const auto s = solveByGathering("closed_cube_lit", o);
  double edgeDepth = 0, innerDepth = 0;
  int edgeCount = 0, innerCount = 0;
  for (ElementId e : s->mesh->leaves()) {
    const Vec3 c = s->mesh->centroid(e);
    const Vec3& n = s->mesh->normal(e);
    double boundary = 1;
    for (int axis = 0; axis < 3; ++axis)
      if (std::abs(n[axis]) < 0.5) boundary = std::min({boundary, c[axis], 1 - c[axis]});
    (boundary < 0.1 ? edgeDepth : innerDepth) += s->mesh->depth(e);
    ++(boundary < 0.1 ? edgeCount : innerCount);
  }
  ASSERT_GT(edgeCount, 0);
  ASSERT_GT(innerCount, 0);
  EXPECT_GT(edgeDepth / edgeCount, innerDepth / innerCount + 1.0);
}

TEST(Gathering, PowerOracleSamplesOnlyTheLinksItKeeps) {
  // The power oracle judges on the disc estimate: a refined link casts no shadow ray.
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.epsilon = 5e-4;
  o.maxDepth = 5;
  const auto s = solveByGathering("cornell_box", o);
  const SolverStats& st = s->solution.stats;
  EXPECT_GT(st.splits, 0u);
  const auto n = static_cast<std::uint64_t>(o.kernelSamples);
  EXPECT_LT(st.oracleShadowRays - n * st.linksSpreadOverSourceParts, st.oracleEvaluations * n);
  EXPECT_GT(st.links, 0u);
}

TEST(Gathering, RejectsBadOptions) {
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  const Visibility visibility(scene);
  SolverOptions o;
  o.gathering.tolerance = 0;
  EXPECT_THROW(solveGathering(mesh, visibility, o), SettingError);
  o = {};
  o.gathering.passes = 0;
  EXPECT_THROW(solveGathering(mesh, visibility, o), SettingError);
}

}  // namespace
}  // namespace radmesh
