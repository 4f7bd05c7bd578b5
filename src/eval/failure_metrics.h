// Mesh-only measures of the ways an oracle fails (`radmesh failures`): refinement down to the
// minimum area along an edge, leaf density in a region, unneeded splits, broken mirror symmetry.
#pragma once

#include <cstddef>

#include "core/vec.h"
#include "mesh/radiosity_mesh.h"

namespace radmesh {

/// Axis-aligned box in world units (inclusive bounds).
struct Box {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  bool contains(const Vec3& p) const { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }
};

/// Size of a refined mesh. Emitting leaves are excluded (the oracles refine receivers).
struct MeshSummary {
  std::size_t leaves = 0;  ///< non-emitting leaves
  int maxDepth = 0;        ///< deepest non-emitting leaf
  double minLeafArea = 0;  ///< world units², smallest non-emitting leaf (0 without any)
};
/// O(leaves).
MeshSummary summarize(const RadiosityMesh& mesh);

/// Leaves along the segment a–b: non-emitting leaves whose centroid is within sqrt(area) of the
/// segment (the first row or two of elements beside it), and how many of those are at the
/// solver's floor: they can not be split again because a child would be smaller than
/// minAreaAbsolute (world units², = SolverOptions::minArea · total scene area) or the leaf is at
/// maxDepth. O(leaves).
struct EdgeRefinement {
  std::size_t band = 0;     ///< leaves beside the segment
  std::size_t atFloor = 0;  ///< of those, leaves at the minimum area or maximum depth
  double fraction() const { return band ? double(atFloor) / double(band) : 0.0; }
};
EdgeRefinement edgeRefinement(const RadiosityMesh& mesh, const Vec3& a, const Vec3& b, double minAreaAbsolute, int maxDepth);

/// Leaf density (non-emitting leaves per world unit² of their area) inside `region` against the
/// density of the leaves in `surface` but outside `region` (leaves are assigned by centroid).
/// Precondition: region ⊂ surface. O(leaves).
struct DensityRatio {
  std::size_t insideLeaves = 0;
  double insideArea = 0;
  std::size_t outsideLeaves = 0;
  double outsideArea = 0;
  /// inside density / outside density; 0 without inside leaves, +inf without outside area.
  double ratio() const;
};
DensityRatio leafDensityRatio(const RadiosityMesh& mesh, const Box& surface, const Box& region);

/// Terminal splits (non-emitting elements whose four children are leaves) and how many of them
/// were not needed: the children's unoccluded direct radiosity at their centroids,
/// ρ · Σ E_emitter · F(point → emitter patch) (luminance), differs by less than `tolerance`
/// (relative: (max − min) / max). Noise-free, and exact in a scene without occluders; the
/// indirect light is left out (it is smoother still). O(terminal splits · 4 · emitters).
struct UnneededSplits {
  std::size_t terminalSplits = 0;
  std::size_t unneeded = 0;
  double fraction() const { return terminalSplits ? double(unneeded) / double(terminalSplits) : 0.0; }
};
UnneededSplits unneededSplits(const RadiosityMesh& mesh, double tolerance);

/// Fraction of the leaves (emitters included) whose mirror image about the plane x = mirrorX
/// has no leaf with the same centroid and area (to `tolerance` world units in position and a
/// relative 1e-3 in area). 0 for a mirror-symmetric mesh. Expected O(leaves) (hashing).
double asymmetricLeafFraction(const RadiosityMesh& mesh, double mirrorX, double tolerance);

}  // namespace radmesh
