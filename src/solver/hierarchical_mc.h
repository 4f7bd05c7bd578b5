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
/// With a sky (Scene::sky), every element's sky irradiance H_sky (solver/sky.h: skyRays
/// escaping rays per element) makes it a source of radiosity E + ρ·H_sky: the patches' is
/// estimated before the first iteration, so the incremental phase shoots ρ·H_sky with the
/// emitted power, and each child of a split gets its own (skyForChildren explains why not the
/// parent's). stats.radiosityRays includes the sky rays (also in stats.skyRays).
/// Throws SettingError for settings out of range (validate); Cancelled once cancel (if not
/// null) is set, checked between iterations and between ray batches (65 536 rays).
Solution solveHierarchicalMonteCarlo(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                                     const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace radmesh
