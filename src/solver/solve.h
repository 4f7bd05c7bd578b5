// One entry point for every solver: solve(kind, ...) dispatches to the hierarchical Monte Carlo
// or the gathering solver.
#pragma once

#include "core/cancel.h"
#include "mesh/radiosity_mesh.h"
#include "solver/options.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Solves mesh's scene with the solver `kind` (solveHierarchicalMonteCarlo or solveGathering,
/// whose documentation says what each does and which options it reads), refining mesh in
/// place. Throws SettingError for options out of range (validate), Cancelled once cancel (if
/// not null) is set, checked between iterations, passes and ray batches.
Solution solve(SolverKind kind, RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
               const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace radmesh
