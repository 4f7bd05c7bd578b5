// Vertex fit: vertex values whose displayed (Gouraud) surface is the least-squares fit of the
// radiosity gathered over every face, rather than the radiosity at the vertices themselves.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cancel.h"
#include "core/rgb.h"
#include "mesh/radiosity_mesh.h"
#include "display/vertex_gather.h"

namespace radmesh {

/// The weight of a face's corners' own gathered values in its fit, as a fraction of a fit
/// point's. They keep the normal equations positive definite (every vertex has a sample with
/// φ = 1), but a corner's value is the field at one point, and at a concave edge or a closed
/// gap that point sees what the face's interior does not (the edge of a bookcase's back 1 mm
/// from a wall sees half the room; its interior sees nothing). At a full fit point's weight the
/// four corners were a fifth of a quad's quadrature and pulled its surface toward them. Chosen
/// on the built-in scenes (2000 × 65536 reference, raw Gouraud, seeds 1-3): weight 1 (before)
/// 0.0078 / 0.0083 / 0.0088 on the Cornell box, 0.0115 / 0.0117 / 0.0117 on the cube room;
/// 0.25: 0.0076 / 0.0080 / 0.0087 and 0.0111 (seed 1); 0.05: 0.0078 / 0.0081 / 0.0088 and
/// 0.0110 / 0.0114 / 0.0113. Lower weights leave weakly supported vertices to the fit points'
/// noise: at 0.05 a bookcase's thin side showed dark blotches (the held-out furnished room's
/// image RMS difference 1.21 at weight 1, 1.35 at 0.25, 1.45 at 0.05, while its raw probe error
/// fell from 0.0182 to 0.0146 and 0.0141 and its bookcase back from 0.0033 toward the path
/// tracer's 3e-5). docs/results.md has the tables. A vertex whose value is an outlier against
/// its faces' fit is weighted less still (fitVertexValues' reweighting), which is what a closed
/// gap's corner needs without a lower weight everywhere.
inline constexpr double kFitCornerWeight = 0.25;

/// Settings of the vertex fit.
struct VertexFitOptions {
  // The defaults are fitOptions(VertexGatherOptions{}): refine's fit (the test
  // Defaults.TheLibrarysDisplayGatherIsRefines checks it).
  /// Points per leaf face, stratified over its area (jittered √K × √K), where B is gathered.
  int pointsPerFace = 16;
  /// Rays per point: shadow rays towards the emitters and bounce rays (the point gather's).
  int lightSamples = 256;
  int bounceRays = 256;
  /// The stopping rule per point (VertexGatherOptions::adaptiveError; lightSamples and
  /// bounceRays are then the most): 0, a fixed count.
  double adaptiveError = 0;
  /// Near hits of the points read the vertices' gathered values
  /// (PointGather::readNearHitsFromVertices) instead of gathering where they land.
  bool nearHitsFromVertices = true;
  /// Faces no wider than this × their corners' harmonic hit distance take their points'
  /// indirect light from the corners' records (VertexGatherOptions::indirectReuse); 0: off.
  double indirectReuse = 0.25;
  /// The precision pass over the points (VertexGatherOptions::relativeError and after).
  double relativeError = 0;
  int maxRayFactor = 16;
  double precisionBudget = 1;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores

  bool operator==(const VertexFitOptions&) const = default;
};

/// The fit's settings from a vertex gather's: options.fitPointsPerFace points per face, each
/// gathered with options.fitRaysPerPoint rays (0: the vertices' lightSamples + bounceRays
/// before their bounce factor; a quarter of them raised the Cornell box's raw Gouraud error
/// 16 %, docs/performance.md), their near hits read off the vertices when
/// options.fitNearHitsFromVertices.
VertexFitOptions fitOptions(const VertexGatherOptions& options);

/// The points where fitVertexValues() wants the radiosity: options.pointsPerFace per leaf,
/// leaf-major in `leaves` order, uniformly distributed by area within each leaf (jittered
/// strata). A pure function of (seed, leaf id, index). Cost O(leaves × points).
std::vector<Vec3> vertexFitPoints(const RadiosityMesh& mesh, std::span<const ElementId> leaves, const VertexFitOptions& options);

/// Replaces `vertexValues` (one per OpenMesh vertex: the radiosity gathered at each vertex) by
/// the values v minimising Σ_f Σ_{samples s of f} w_s (G_v(x_s) − B_s)², where the samples of
/// leaf face f are its vertexFitPoints, each of weight w = area_f / (points + corners), and its
/// corners (their gathered values) at kFitCornerWeight · w (they keep the system positive definite; a
/// corner's point value at a concave edge or a closed gap is not its face's light), and G_v is
/// the face's fan interpolating v, its centre value
/// the display's (FanCentreWeights, without PolygonFan's clamp). That is the
/// least-squares (L2) projection of the gathered field onto the displayed surfaces, by a
/// quadrature, and it is what the displayed error measures.
///
/// Why: a vertex value that is the radiosity at the vertex is right only where the field is
/// linear across the faces around it. Where a face does not resolve the field (a contact
/// shadow under a seat that a leg's top vertex sees, the steep rise of a dark face towards a
/// floor), interpolating point values shows the wrong mean over the whole face; the fit shows
/// the face's gathered light (measured: the default refine's corrected Gouraud error −20 % on
/// the Cornell box, −11 % on the cube room; README). Values are clamped to ≥ 0 per channel.
/// `values` holds B at `points` (same order, from vertexFitPoints with the same leaves and
/// options). The normal equations are solved by Eigen's conjugate gradients with a diagonal
/// preconditioner (should they not converge in 1000 iterations, every vertex keeps its value);
/// a vertex on no leaf face keeps its value. Then one reweighting (Huber's M-estimator by
/// iteratively reweighted least squares): a vertex whose own value lies further from the fit
/// than 3 × its noise (√luminanceVariance) plus 0.1 × the fitted luminance has its sample's
/// weight scaled by that allowance over its residual, and the system is solved again (the
/// corner of a closed gap's face sees half the room while the face sees nothing). Cost
/// O(samples × corners² + 2 × iterations × nonzeros).
void fitVertexValues(const RadiosityMesh& mesh, std::span<const ElementId> leaves, const VertexFitOptions& options,
                     std::span<const Vec3> points, std::span<const Rgb> values, std::span<GatherSample> vertexValues);

/// vertexFitPoints() of every leaf, B there by `gather` (in parallel, streams apart from the
/// vertices' and the display refinement's), the precision pass over those points
/// (options.relativeError, precisionPassFactors), then fitVertexValues(). Adds the rays traced
/// to `rays`; throws Cancelled when `cancel` is set. Deterministic for a seed whatever the
/// threads. Cost: leaves × pointsPerFace point gathers, (1 + precisionBudget)× at most.
/// With `records` (the vertices' IndirectRecords, one per OpenMesh vertex) and
/// options.indirectReuse > 0, the points on faces that qualify trace half their shadow rays and
/// no bounce rays (PointGather::radiosityOnLeaf). Returns how many leaves did.
std::size_t fitVertexValuesByGather(const RadiosityMesh& mesh, const PointGather& gather, const VertexFitOptions& options,
                                    std::span<GatherSample> vertexValues, std::uint64_t& rays,
                                    const CancelToken* cancel = nullptr, std::span<const IndirectRecord> records = {});

}  // namespace radmesh
