// Display refinement: after the solve, split the leaves whose displayed (Gouraud) radiosity is
// furthest from the radiosity gathered inside them, so the faces go where the picture needs them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/cancel.h"
#include "mesh/radiosity_mesh.h"
#include "solver/options.h"
#include "display/vertex_gather.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Settings of refineForDisplay().
struct DisplayRefineOptions {
  /// Split until the mesh has this many leaves (each split adds 3; it stops at the last split
  /// that fits, or earlier when no splittable leaf has a measurable error).
  std::size_t targetLeaves = 0;
  /// The point gather used for the vertices and the test points (rays, seed, threads).
  VertexGatherOptions gather;
  /// A leaf is split only when its children are at least this large (world units²) and its
  /// depth is below maxDepth: the solver's limits (refine passes its min_area × the scene's
  /// area and its max_depth).
  double minChildArea = 0;
  int maxDepth = SolverOptions{}.maxDepth;
};

/// Why refineForDisplay() stopped.
enum class DisplayRefineStop {
  Budget,          ///< no further split fits targetLeaves (each adds 3 leaves)
  NoneMeasurable,  ///< no splittable leaf's estimated display error is above its noise
};

/// What refineForDisplay() did.
struct DisplayRefineStats {
  std::size_t splits = 0;
  int rounds = 0;
  DisplayRefineStop stop = DisplayRefineStop::Budget;
  std::uint64_t rays = 0;  ///< every gather ray: vertexRays + testPointRays + fitPointRays
  std::uint64_t vertexRays = 0;     ///< the mesh vertices' gathers (near hits included)
  std::uint64_t testPointRays = 0;  ///< the split tests' points
  std::uint64_t fitPointRays = 0;   ///< the vertex fit's points
  std::size_t testPoints = 0;            ///< the split tests' points
  std::size_t testPointsAtVertices = 0;  ///< of them, T-vertices already gathered (read, no rays)
  std::size_t testPointsShared = 0;      ///< of them, midpoints another tested leaf gathered (read)
  std::size_t vertices = 0;              ///< mesh vertices gathered
  std::size_t verticesInterpolated = 0;  ///< of them, interpolated (gatherVertices, irradiance caching)
  std::size_t fitFaces = 0;              ///< leaves the fit gathered points on
  std::size_t fitFacesReusing = 0;       ///< of them, leaves whose points took their corners' indirect light
  double seconds = 0;
};

/// Splits leaves of a solved mesh (radiosity stored on its faces) where the displayed surface
/// is wrong, and returns the gathered radiosity of every vertex of the result (as
/// gatherVertexRadiosity() would, indexed by OpenMesh vertex).
///
/// A leaf's display error is estimated at the points its split would add (edge midpoints and,
/// for a quad, the centre): there the Gouraud surface is the mean of the corner values, and
/// the gathered radiosity says what it should be (a midpoint that is already a vertex, a
/// T-vertex a finer neighbour made, reads that vertex's gathered value, and the midpoint of an
/// edge two tested leaves share is gathered once for both). The estimate is area × mean over the points
/// of (Δ luminance)² minus the noise variance of Δ (the gather's sample variances), so pure
/// noise does not attract splits. With gather.indirectReuse > 0 the vertices record their
/// indirect light (IndirectRecord) and the test points of a leaf whose corners allow it within
/// 0.4 × that radius take it from them (PointGather::radiosityOnLeaf), as the fit's points do
/// within the full radius. The vertices and the test points each get the precision
/// pass (gather.relativeError, precisionPassFactors). Rounds split the largest estimates (at
/// most a quarter of the leaves per round, so new leaves are judged before the budget is spent
/// on one place);
/// children inherit the leaf's solved radiosity while the pass gathers (bounce rays read it),
/// and at the end (after the vertex fit, when gather.fitPointsPerFace > 0: vertex_fit.h) each
/// new leaf's face radiosity becomes the mean of its corners' values.
/// Deterministic for a seed whatever the threads. Cost per round: (new vertices + 4 × new
/// leaves) × (lightSamples + bounceRays) rays; the fit, leaves × fitPointsPerFace more; each
/// at most (1 + precisionBudget)× with the precision pass.
std::vector<Rgb> refineForDisplay(RadiosityMesh& mesh, const Visibility& visibility, const DisplayRefineOptions& options,
                                  DisplayRefineStats* stats = nullptr, const CancelToken* cancel = nullptr);

}  // namespace radmesh
