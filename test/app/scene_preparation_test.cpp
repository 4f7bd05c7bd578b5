// Tests of prepareScene: contact cuts remove the floor under blocks, and the blocks come out as
// bright as the path tracer says.
#include "app/scene_preparation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "eval/reference.h"
#include "mesh/radiosity_mesh.h"
#include "scene/obj_reader.h"
#include "solver/hierarchical_mc.h"
#include "support/test_scenes.h"
#include "visibility/visibility.h"

namespace radmesh::app {
namespace {

using test::loadScene;

std::uint32_t materialIndex(const Scene& s, const std::string& name) {
  for (std::uint32_t m = 0; m < s.materials.size(); ++m)
    if (s.materials[m].name == name) return m;
  ADD_FAILURE() << "no material " << name;
  return 0;
}

double materialArea(const Scene& s, std::uint32_t material) {
  double area = 0;
  for (const Patch& p : s.patches)
    if (p.material == material) area += p.area;
  return area;
}

TEST(PrepareScene, RemovesTheFloorUnderTheBoxAndNothingElse) {
  Scene s = loadScene("box_on_floor");
  const std::size_t before = s.patches.size();
  const ScenePreparation done = prepareScene(s, true);
  EXPECT_EQ(done.cutPatches, 1u);
  // The 2 × 2 floor is longer than kContactPieceSize (3) × the 0.6 × 0.6 footprint's side, so it
  // is first split once away from the footprint, then the footprint's four lines cut the piece
  // that holds it into five: six pieces, one of them under the box.
  EXPECT_EQ(done.pieces, 6u);
  EXPECT_EQ(done.hiddenPieces, 1u);
  EXPECT_NEAR(done.hiddenArea, 0.36, 1e-12);
  EXPECT_EQ(s.patches.size(), before - 1 + 6 - 1);
  EXPECT_NEAR(materialArea(s, materialIndex(s, "room")), 4 * 6 - 0.36, 1e-9);  // six 2 × 2 faces
}

TEST(PrepareScene, TheCornellBoxLosesExactlyTheBlocksFootprints) {
  // The blocks are upright prisms without bottoms, so each footprint is the block's top face.
  Scene s = loadScene("cornell_box");
  double tops = 0;
  for (const Patch& p : s.patches)
    if (p.normal.y() > 1 - 1e-9 && s.corner(p, 0).y() > 1) tops += p.area;  // upward faces above the floor
  const ScenePreparation done = prepareScene(s, true);
  EXPECT_EQ(done.cutPatches, 1u);  // the floor
  // Each footprint is one piece or more: the short block's cut lines run on through the piece
  // that holds the tall block's footprint, and cut it too.
  EXPECT_GE(done.hiddenPieces, 2u);
  EXPECT_NEAR(done.hiddenArea, tops, 1e-9 * tops);
  Scene asRead = loadScene("cornell_box");
  const ScenePreparation none = prepareScene(asRead, false);
  EXPECT_EQ(none.cutPatches, 0u);
  EXPECT_EQ(asRead.patches.size(), 24u);
}

/// Area-weighted mean radiosity (red channel) of each patch of `material`: solver leaves
/// against reference probes, with the reference's standard error of that mean.
struct FaceMeans {
  double solved = 0, reference = 0, referenceError = 0, area = 0;
  double powerShare = 0;  ///< the face's A·B over the scene's Σ A·B (red), from the solution
};

/// The patches compared: those for which `compared(scene, patch)` holds.
using PatchFilter = std::function<bool(const Scene&, const Patch&)>;

std::vector<FaceMeans> faceMeans(const std::string& sceneName, const PatchFilter& compared, bool contactCuts, int probes,
                                 const ReferenceOptions& ro, const SolverOptions& so) {
  Scene scene = loadScene(sceneName);
  prepareScene(scene, contactCuts);
  const Visibility visibility(scene);
  RadiosityMesh mesh(scene);
  const Solution solution = solveHierarchicalMonteCarlo(mesh, visibility, so);
  // Probes on the compared faces only, as many as `probes` over the whole scene would give them.
  std::vector<Probe> onFaces;
  for (const Probe& probe : stratifiedProbes(scene, probes, 16, ro.seed))
    if (compared(scene, scene.patches[probe.patch])) onFaces.push_back(probe);
  const Reference ref = computeReferenceAt(scene, visibility, std::move(onFaces), ro);
  double scenePower = 0;
  for (ElementId e : mesh.leaves()) scenePower += solution.radiosity[e].r * mesh.area(e);
  std::vector<FaceMeans> faces;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    if (!compared(scene, scene.patches[p])) continue;
    FaceMeans f;
    for (ElementId e : mesh.leaves())
      if (mesh.patch(e) == p) {
        f.solved += solution.radiosity[e].r * mesh.area(e);
        f.area += mesh.area(e);
      }
    f.powerShare = f.solved / scenePower;
    f.solved /= f.area;
    double probeArea = 0, variance = 0;
    for (std::size_t k = 0; k < ref.probes.size(); ++k)
      if (ref.probes[k].patch == p) {
        f.reference += ref.radiosity[k].r * ref.probes[k].area;
        variance += std::pow(ref.standardError[k].r * ref.probes[k].area, 2);
        probeArea += ref.probes[k].area;
      }
    f.reference /= probeArea;
    f.referenceError = std::sqrt(variance) / probeArea;
    faces.push_back(f);
  }
  return faces;
}

/// Σ A·B (red) over the faces, solver and reference, and the reference's standard error of it.
struct Totals {
  double solved = 0, reference = 0, referenceError = 0;
};

Totals totals(const std::vector<FaceMeans>& faces) {
  Totals t;
  for (const FaceMeans& f : faces) {
    t.solved += f.area * f.solved;
    t.reference += f.area * f.reference;
    t.referenceError += std::pow(f.area * f.referenceError, 2);
  }
  t.referenceError = std::sqrt(t.referenceError);
  return t;
}

TEST(PrepareScene, TheCornellBlocksSidesAreAsBrightAsThePathTracerSays) {
  // Issue 10: the Cornell box's floor is one quad running under both blocks. Uncut, the floor
  // elements that straddle a footprint average lit and hidden radiosity and shoot part of
  // their power into the block, where it is lost: the block sides, lit mostly by the floor and
  // the walls, came out 3-5 % dark. Cut, their total Σ A·B must match the path tracer's.
  ReferenceOptions ro;
  ro.probes = 20000;  // the test was written for 20000 probes (the default is now 2000)
  ro.pathsPerProbe = 256;
  SolverOptions so;  // the default oracle and ε, as `refine` runs, with 4× its rays:
  so.monteCarlo.rays = 800000;
  const PatchFilter blockSides = [](const Scene& s, const Patch& p) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < p.cornerCount; ++k) c += s.corner(p, k);
    c /= p.cornerCount;
    const bool inBlocks = c.x() > 60 && c.x() < 480 && c.z() > 60 && c.z() < 460 && c.y() > 1 && c.y() < 335;
    return inBlocks && std::abs(p.normal.y()) < 0.5;  // vertical: not the tops
  };
  const auto cut = faceMeans("cornell_box", blockSides, true, 20000, ro, so);
  const auto uncut = faceMeans("cornell_box", blockSides, false, 20000, ro, so);
  ASSERT_EQ(cut.size(), 8u);
  const Totals c = totals(cut), u = totals(uncut);
  // Noise of the ratio: the reference's standard error of Σ A·B is 0.13 % (256 paths); the
  // solver's, measured over seeds 1-4 at these 800 000 rays, 0.23 % (cut 0.9962, 0.9997, 0.9975,
  // 1.0015; at the default 200 000 rays 0.66 %, which is why this test shoots 4×). 1 % is
  // about 4 combined standard deviations. Uncut gave 0.9729, 0.9695, 0.9696, 0.9743: the 0.99
  // bound sits 7 of them from both, so the test tells a cut floor from an uncut one.
  EXPECT_NEAR(c.solved / c.reference, 1.0, 0.01) << "reference standard error " << c.referenceError / c.reference;
  EXPECT_LT(u.solved / c.reference, 0.99);
}

TEST(PrepareScene, TheBoxOnTheFloorIsAsBrightAsThePathTracerSays) {
  // The floor of box_on_floor is one quad running under the box. Cut, every box face must
  // match the path tracer within 1 %, or within 3 standard errors of the two estimates.
  ReferenceOptions ro;
  ro.probes = 20000;  // as above
  ro.pathsPerProbe = 256;
  SolverOptions so;
  so.monteCarlo.rays = 800000;
  const PatchFilter box = [](const Scene& s, const Patch& p) { return s.materials[p.material].name == "box"; };
  const auto cut = faceMeans("box_on_floor", box, true, 20000, ro, so);
  ASSERT_EQ(cut.size(), 5u);
  for (std::size_t f = 0; f < cut.size(); ++f) {
    // The solver's standard error: an iteration's rays carry equal shares of the power they
    // shoot, so a face holding the share s of the scene's Σ A·B is hit about s·R times; its
    // estimate is a binomial count, relative deviation 1/sqrt(s·R), and the final value
    // averages 1 + averagingIterations such estimates. (Stratified sources only lower it.)
    const double hits = cut[f].powerShare * static_cast<double>(so.monteCarlo.rays);
    const double solverSe = cut[f].reference / std::sqrt(hits * (1 + so.monteCarlo.averagingIterations));
    const double se = std::hypot(solverSe, cut[f].referenceError);
    EXPECT_NEAR(cut[f].solved, cut[f].reference, std::max(0.01 * cut[f].reference, 3 * se))
        << "box face " << f << " (reference standard error " << cut[f].referenceError << ", solver's about " << solverSe
        << ")";
  }
}

}  // namespace
}  // namespace radmesh::app
