// Test support shared by the solver tests: a scene solved by either solver, kept alive with its
// mesh (the mesh points into the scene, so the pair lives behind one pointer), and patch means.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mesh/radiosity_mesh.h"
#include "scene/obj_reader.h"
#include "support/test_scenes.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"
#include "visibility/visibility.h"

namespace radmesh::test {

enum class Solver { Hmc, Gather };

/// A scene, its refined mesh and the solution; links only for the gathering solver.
struct Solved {
  Scene scene;
  std::unique_ptr<RadiosityMesh> mesh;
  Solution solution;
  std::vector<GatherLink> links;
};

/// Solves `scene` with `solver` and `options`.
inline std::unique_ptr<Solved> solve(Scene scene, Solver solver, const SolverOptions& options) {
  auto s = std::make_unique<Solved>();
  s->scene = std::move(scene);
  s->mesh = std::make_unique<RadiosityMesh>(s->scene);
  const Visibility visibility(s->scene);
  s->solution = solver == Solver::Hmc ? solveHierarchicalMonteCarlo(*s->mesh, visibility, options)
                                      : solveGathering(*s->mesh, visibility, options, {}, nullptr, &s->links);
  return s;
}

/// Solves the built-in test scene NAME.
inline std::unique_ptr<Solved> solve(const std::string& name, Solver solver, const SolverOptions& options) {
  return solve(loadScene(name), solver, options);
}

/// Area-weighted mean radiosity over the leaves of one input patch.
inline Rgb patchMean(const Solved& s, std::uint32_t patch) {
  Rgb sum;
  double area = 0;
  for (ElementId e : s.mesh->leaves())
    if (s.mesh->patch(e) == patch) {
      sum += s.solution.radiosity[e] * s.mesh->area(e);
      area += s.mesh->area(e);
    }
  return sum * (1.0 / area);
}

/// Its red channel.
inline double redMean(const Solved& s, std::uint32_t patch) { return patchMean(s, patch).r; }

}  // namespace radmesh::test
