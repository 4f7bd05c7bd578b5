// Hierarchical Monte Carlo radiosity (Bekaert et al. 1998): stochastic Jacobi shooting with
// per-ray hierarchical refinement driven by a pluggable oracle, and push-pull.
#pragma once

#include "core/cancel.h"
#include "mesh/radiosity_mesh.h"
#include "solver/options.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Solves the radiosity of mesh's scene, refining mesh in place. Deterministic: the same
/// options (seed included) give the same mesh and radiosity for any thread count.
/// Options used: everything but options.gathering (which is validated all the same).
/// Throws SettingError for settings out of range (validate); Cancelled once cancel (if not
/// null) is set, checked between iterations and between ray batches (65 536 rays).
Solution solveHierarchicalMonteCarlo(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                                     const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace radmesh
