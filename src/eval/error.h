// Errors of a solved radiosity mesh against a path-traced reference, for the flat leaves and
// for the Gouraud (vertex-interpolated) reconstruction users see.
#pragma once

#include <span>

#include "eval/reference.h"
#include "io/export_mesh.h"
#include "mesh/radiosity_mesh.h"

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
struct MeshError {
  ErrorMetrics flat;
  ErrorMetrics gouraud;
  double referenceNoise = 0;
};

/// Radiosity of the Gouraud reconstruction at point p of leaf e: the leaf's face polygon
/// (T-vertices included) fanned from its centroid (value: the mean of its vertices), as
/// io's triangulated() writes it, interpolated linearly. vertexRadiosity is indexed by
/// OpenMesh vertex index (RadiosityMesh::toExportMesh order).
Rgb gouraudRadiosity(const RadiosityMesh& mesh, std::span<const Rgb> vertexRadiosity, ElementId leaf, const Vec3& p);

/// Compares the mesh's stored face radiosity (flat) and exported vertex radiosity (Gouraud)
/// with the reference at every probe not on an emitter. Cost: O(probes × depth).
MeshError meshError(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference);

}  // namespace radmesh
