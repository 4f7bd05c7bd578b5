// Tests of the per-surface mean comparison and of the reference and solver on a two-sided lamp
// made of two coincident opposite polygons (issue 10).
#include "eval/surface_means.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "formfactor/formfactor.h"
#include "scene/obj_reader.h"
#include "eval/error.h"
#include "solver/hierarchical_mc.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

TEST(PlanarSurfaces, GroupCoplanarPatchesOfOneMaterial) {
  // Cornell box: floor, ceiling (8 quads around the light), light, back, green, red (two
  // triangles 0.7° apart: the wall is non-planar by 3.2 mm) and 5 faces per block.
  const Scene box = loadScene("cornell_box");
  const auto surfaces = planarSurfaces(box);
  ASSERT_EQ(surfaces.size(), 16u);
  EXPECT_EQ(surfaces[1].patches.size(), 8u);  // the ceiling
  EXPECT_EQ(surfaces[1].name, "white -y -548.8");
  double area = 0;
  for (const auto& s : surfaces) area += s.area;
  EXPECT_NEAR(area, box.totalArea(), 1e-9 * area);
  EXPECT_EQ(planarSurfaces(loadScene("cornell_empty")).size(), 6u);
  // The two lamp quads are coplanar and one material but face opposite ways: two surfaces.
  EXPECT_EQ(planarSurfaces(loadScene("two_sided_lamp")).size(), 8u);
}

TEST(PlanarSurfaces, ATurningFanOfTrianglesJoinsTheFirstSurfaceWithin1Degree) {
  // 40 triangles through the origin, triangle k's normal turned 0.3° × k about one axis from a
  // normal along no axis (so the normals cross the lookup's cells irregularly). A patch joins
  // the first-made surface whose first patch's normal is within 1°: 0°, 0.3°, 0.6°, 0.9° form
  // one, 1.2° starts the next (1.2° from 0°), and so on: 10 surfaces of 4 in order. All lie in
  // planes through the origin with one material, so they print alike and must be numbered
  // apart.
  const Vec3 base = Vec3(0.3, 0.8, 0.52).normalized();
  const Vec3 axis = base.cross(Vec3::UnitX()).normalized();
  std::ostringstream obj;
  constexpr int kTriangles = 40;
  for (int k = 0; k < kTriangles; ++k) {
    const double angle = 0.3 * k * M_PI / 180;
    const Vec3 n = base * std::cos(angle) + axis.cross(base) * std::sin(angle);  // base ⟂ axis
    const Vec3 t1 = axis, t2 = n.cross(t1);  // t1 × t2 = n
    for (const Vec3& p : {Vec3(Vec3::Zero()), t1, t2}) obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    obj << "f " << 3 * k + 1 << ' ' << 3 * k + 2 << ' ' << 3 * k + 3 << '\n';
  }
  std::istringstream in(obj.str());
  SceneLighting sky;
  sky.sky = Rgb{1, 1, 1};
  const Scene scene =
      parseObj(in, "fan.obj", [](const std::string&) { return std::unique_ptr<std::istream>(); }, sky);
  ASSERT_EQ(scene.patches.size(), static_cast<std::size_t>(kTriangles));
  const auto surfaces = planarSurfaces(scene);
  ASSERT_EQ(surfaces.size(), static_cast<std::size_t>(kTriangles / 4));
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    EXPECT_EQ(surfaces[s].patches, (std::vector<std::uint32_t>{static_cast<std::uint32_t>(4 * s), static_cast<std::uint32_t>(4 * s + 1),
                                                              static_cast<std::uint32_t>(4 * s + 2),
                                                              static_cast<std::uint32_t>(4 * s + 3)}));
    for (std::size_t t = 0; t < s; ++t) EXPECT_NE(surfaces[s].name, surfaces[t].name);
  }
}

TEST(SurfaceMeans, DisplayedMeanIsTheProbesWeightedMeanOfWhatIsShown) {
  // parallel_squares' receiver, unsplit, stores 1.5 (the flat solution), while its displayed
  // (Gouraud) surface is the linear field 1 + 0.2·x from its vertex values, which the fan
  // reproduces exactly. The reference says 1.0 at every probe. So the displayed mean is
  // Σ a_k (1 + 0.2·x_k) / Σ a_k over the receiver's probes, to rounding, and its relative
  // difference that minus 1 (near 0.1); the solution's stays (1.5 − 1)/1.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  const std::uint32_t receiver = scene.materials[scene.patches[0].material].isEmitter() ? 1 : 0;
  std::vector<Rgb> radiosity(mesh.elementCount(), Rgb::grey(7));
  radiosity[receiver] = Rgb::grey(1.5);
  mesh.storeRadiosity(radiosity);
  std::vector<Rgb> vertexValues;
  for (auto v : mesh.surface().vertices()) vertexValues.push_back(Rgb::grey(1 + 0.2 * mesh.surface().point(v)[0]));
  const ExportMesh exported = mesh.toExportMesh(vertexValues);
  Reference ref;
  double weighted = 0, weight = 0;
  for (const Probe& p : stratifiedProbes(scene, 64, 16, 5)) {
    ref.probes.push_back(p);
    ref.radiosity.push_back(Rgb::grey(p.patch == receiver ? 1.0 : 7.0));
    ref.standardError.push_back(Rgb::grey(0.01));
    if (p.patch == receiver) {
      weighted += p.area * (1 + 0.2 * p.point.x());
      weight += p.area;
    }
  }
  const MeshError e = meshError(mesh, exported, ref);
  ASSERT_EQ(e.gouraudAtProbes.size(), ref.probes.size());
  const auto means = surfaceMeans(mesh, ref, e.gouraudAtProbes);
  const auto shown = std::find_if(means.begin(), means.end(), [&](const SurfaceMean& m) { return m.name.rfind("receiver", 0) == 0; });
  ASSERT_NE(shown, means.end());
  ASSERT_TRUE(shown->displayed.has_value());
  EXPECT_NEAR(shown->displayed->luminance(), weighted / weight, 1e-12);
  EXPECT_NEAR(shown->displayedRelativeDifference, weighted / weight - 1, 1e-12);
  EXPECT_NEAR(shown->relativeDifference, 0.5, 1e-12);
  // Without the displayed values there is no displayed mean; with the wrong count, an error.
  EXPECT_FALSE(surfaceMeans(mesh, ref).front().displayed.has_value());
  EXPECT_THROW(surfaceMeans(mesh, ref, std::span(e.gouraudAtProbes).first(3)), std::invalid_argument);
}

/// Wall point behind the lamp's centre, the lamp's quad facing it, and the room's constants.
struct Lamp {
  static constexpr double rho = 0.5, emission = 1.0;
  static constexpr double fCentre = 0.357685;  // Lambert at (1, 1, 0), tools/scenes comment
  std::array<Vec3, 4> back{Vec3(0.8, 0.8, 0.3), Vec3(0.8, 1.2, 0.3), Vec3(1.2, 1.2, 0.3), Vec3(1.2, 0.8, 0.3)};
  double direct(const Vec3& x) const { return emission * pointToPolygonFormFactor(x, Vec3(0, 0, 1), back); }
};

TEST(TwoSidedLamp, ReferenceIsNeverBelowLambertsDirectLight) {
  // The wall z = 0 behind a two-sided lamp made of two coincident opposite quads. At every probe
  // x: B = ρ(E·F(x → lamp) + H_indirect) ≥ ρ·E·F(x), and H_indirect ≤ max B over the room's
  // walls ≤ ρ E F_max/(1 − ρ) (max B ≤ ρ(E F_max + max B)), F_max = F at the wall centre. The
  // reference is unbiased with standard error σ_k per probe, so each probe lies above the lower
  // bound − 4σ_k; with ~100 probes an unbiased estimator fails that with probability < 1e-2 —
  // and their mean ratio to the direct part must exceed 1 by the indirect part, the issue's
  // failure being 0.74×. Reporting the back quad at a hit from the lamp's front (Embree's
  // arbitrary choice between the twins) stopped the walk: the direct light through MIS lost its
  // bounce half.
  const Scene scene = loadScene("two_sided_lamp");
  const Visibility visibility(scene);
  ReferenceOptions o;
  o.probes = 3000;
  o.minProbesPerPatch = 64;
  o.pathsPerProbe = 256;
  const Reference ref = computeReference(scene, visibility, o);
  const Lamp lamp;
  const double upperIndirect = Lamp::rho * Lamp::rho * Lamp::emission * Lamp::fCentre / (1 - Lamp::rho);
  double ratioSum = 0;
  int count = 0;
  for (std::size_t k = 0; k < ref.probes.size(); ++k) {
    const Vec3& x = ref.probes[k].point;
    if (std::abs(x.z()) > 1e-9 || std::abs(x.x() - 1) > 0.4 || std::abs(x.y() - 1) > 0.4) continue;  // behind the lamp
    const double direct = Lamp::rho * lamp.direct(x);
    const double b = ref.radiosity[k].r, sigma = ref.standardError[k].r;
    EXPECT_GE(b, direct - 4 * sigma) << "probe at " << x.transpose();
    EXPECT_LE(b, direct + upperIndirect + 4 * sigma) << "probe at " << x.transpose();
    ratioSum += b / direct;
    ++count;
  }
  ASSERT_GT(count, 20);
  EXPECT_GT(ratioSum / count, 1.0);
}

TEST(TwoSidedLamp, SolverAndReferenceAgreePerSurface) {
  // hmc against the reference per planar surface: within 1 % or 3 standard errors of the two
  // combined, whichever is larger. hmc's own noise: a surface with area share a gets ≈ a·R of
  // each iteration's R rays (more with the later iterations), so σ/B ≤ 1/sqrt(a·R).
  const Scene scene = loadScene("two_sided_lamp");
  const Visibility visibility(scene);
  ReferenceOptions ro;
  ro.probes = 3000;
  ro.minProbesPerPatch = 64;
  ro.pathsPerProbe = 256;
  const Reference ref = computeReference(scene, visibility, ro);
  RadiosityMesh mesh(scene);
  SolverOptions o;
  o.monteCarlo.rays = 400000;
  solveHierarchicalMonteCarlo(mesh, visibility, o);
  const auto means = surfaceMeans(mesh, ref);
  ASSERT_EQ(means.size(), 8u);
  for (const SurfaceMean& m : means) {
    const double b = m.reference.luminance();
    const double referenceSe = m.referenceLuminanceStandardError;
    const double solverSe = b / std::sqrt(m.area / scene.totalArea() * static_cast<double>(o.monteCarlo.rays));
    const double tolerance = std::max(0.01 * b, 3 * std::hypot(referenceSe, solverSe));
    EXPECT_NEAR(m.solution.luminance(), b, tolerance) << m.name;
  }
}

}  // namespace
}  // namespace radmesh
