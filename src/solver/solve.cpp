// The one dispatch over the solvers.
#include "solver/solve.h"

#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"

namespace radmesh {

Solution solve(SolverKind kind, RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
               const ProgressCallback& progress, const CancelToken* cancel) {
  switch (kind) {
    case SolverKind::Gathering:
      return solveGathering(mesh, visibility, options, progress, cancel);
    case SolverKind::MonteCarlo:
      break;
  }
  return solveHierarchicalMonteCarlo(mesh, visibility, options, progress, cancel);
}

}  // namespace radmesh
