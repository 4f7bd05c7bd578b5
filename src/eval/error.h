// Errors of a solved radiosity mesh against a path-traced reference, for the flat leaves and
// for the Gouraud (vertex-interpolated) reconstruction users see.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "eval/reference.h"
#include "mesh/radiosity_mesh.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// Error of one reconstruction over the probes.
struct ErrorMetrics {
  /// Area-weighted relative L2 of luminance: sqrt(Σ w (Lm − Lr)²) / sqrt(Σ w Lr²).
  double relativeL2Luminance = 0;
  /// The same per channel (r, g, b).
  double relativeL2[3] = {0, 0, 0};
  /// 95th percentile (by area) of the per-probe relative luminance error |Lm − Lr| / mean Lr.
  double percentile95 = 0;
};

/// Errors of the flat and Gouraud reconstructions; the reference's own noise in the same norm
/// (sqrt(Σ w σ²)/sqrt(Σ w Lr²)) must be well below them for a ranking to mean anything.
/// The metrics restricted to one region of the scene (a subset of the probes).
struct RegionError {
  ErrorMetrics flat;
  ErrorMetrics gouraud;
  std::size_t probes = 0;     ///< non-emitter probes in the region
  double area = 0;            ///< world units² they stand for
  double referenceNoise = 0;  ///< the reference's own noise over the region (as MeshError's)
};

struct MeshError {
  ErrorMetrics flat;
  ErrorMetrics gouraud;
  double referenceNoise = 0;
  /// The Gouraud (displayed) radiosity at every reference probe, emitters' included, in the
  /// reference's probe order: for per-surface means of what is displayed (eval/surface_means.h).
  std::vector<Rgb> gouraudAtProbes;
  /// Per region name ("penumbra", "concave_edges", "open_lit_floor"); empty unless the probes
  /// were classified (meshError overload with ProbeRegions). The p95 of a region is relative to
  /// the whole scene's mean luminance, so regions compare on one scale.
  std::map<std::string, RegionError> regions;
};

/// Settings of the probe classification into error regions.
struct RegionOptions {
  /// Fixed emitter sample points (shared by all probes) for the visible fraction.
  int emitterSamples = 48;
  /// A probe is in penumbra when penumbraLow < visible fraction < penumbraHigh.
  double penumbraLow = 0.05;
  double penumbraHigh = 0.95;
  /// Half-width of the concave-edge bands as a fraction of the scene's bounding-box diagonal.
  double edgeBandFraction = 0.02;
  /// Open lit floor: patch normal · up above this and visible fraction ≥ penumbraHigh.
  double floorCosine = 0.9;
  std::uint64_t seed = 1;
};

/// Region membership of every probe.
struct ProbeRegions {
  /// Per probe: fraction of the emitter samples facing it (both cosines > 0) that are
  /// unoccluded; 0 when none faces it (the probe gets no direct light at all).
  std::vector<double> visibleFraction;
  /// Region names; bit k of mask[probe] says the probe is in names[k].
  std::vector<std::string> names;
  std::vector<std::uint8_t> mask;
  double edgeBand = 0;  ///< band half-width used, world units
};

/// Visible fraction of a fixed set of `samples` emitter points (chosen by area over all
/// emitting patches, stratified, deterministic in seed) from each probe, by shadow rays.
/// Cost: probes × samples shadow rays (parallel; the result does not depend on threads).
std::vector<double> emitterVisibleFraction(const Scene& scene, const Visibility& visibility, std::span<const Probe> probes,
                                           int samples, std::uint64_t seed);

/// Classifies probes: "penumbra" (partial direct visibility), "concave_edges" (within the band
/// of an edge where a patch meets another non-coplanar patch on its front side, the two
/// facing each other), "open_lit_floor" (patch normal · up > floorCosine, up = the first
/// camera's up or +y, and fully lit). Cost: the shadow rays above; the crease edges and the
/// bands are found through a grid of cells no smaller than the band (or 1/64 of the scene's
/// diagonal), so each patch edge meets only the patches near it and each probe only the
/// creases near it: O(E·k) for E patch edges and k patches per cell.
ProbeRegions classifyProbes(const Scene& scene, const Visibility& visibility, std::span<const Probe> probes,
                            const RegionOptions& options = {});

/// Radiosity of the Gouraud reconstruction at point p of leaf `leaf`: the leaf's face polygon
/// (T-vertices included) as its PolygonFan (surface/polygon_fan.h: fanned from its area
/// centroid, whose value is the mean of its vertices), the surface triangulated() writes,
/// interpolated linearly. exported is mesh.toExportMesh() (faces and vertices in OpenMesh
/// index order). Cost O(corners of the leaf).
Rgb gouraudRadiosity(const RadiosityMesh& mesh, const ExportMesh& exported, ElementId leaf, const Vec3& p);

/// Compares the mesh's stored face radiosity (flat) and exported vertex radiosity (Gouraud, as
/// gouraudRadiosity) with the reference at every probe not on an emitter. exported must be
/// mesh.toExportMesh() (std::invalid_argument if its face count differs). Cost: O(probes × depth).
MeshError meshError(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference);

/// The errors of a triangle mesh that is not the leaves' own (mesh/simplify.h's simplified()):
/// a probe's Gouraud value is the vertex radiosity interpolated in the triangle of its patch's
/// surface that holds it (the nearest one, weights clamped, at a surface's rim), its flat value
/// that triangle's face radiosity; the rest as meshError(), regions included.
/// triangleSurface: per triangle, its surface id; patchSurface: per patch of mesh's scene, the
/// id of the surface it belongs to (std::invalid_argument on size mismatches or a face that is
/// not a triangle). Cost O(probes × triangles of a surface), parallel over the probes.
MeshError triangleMeshError(const RadiosityMesh& mesh, const ExportMesh& triangles,
                            std::span<const std::uint32_t> triangleSurface, std::span<const std::uint32_t> patchSurface,
                            const Reference& reference, const ProbeRegions& regions);

/// meshError() above, plus MeshError::regions from a classification of reference.probes (same order
/// and size; throws std::invalid_argument otherwise).
MeshError meshError(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference,
                    const ProbeRegions& regions);

}  // namespace radmesh
