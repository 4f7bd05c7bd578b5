// simplified(): fewer display triangles for the same picture — OpenMesh's Decimater with a
// module that bounds the change of the displayed vertex colours, every surface boundary kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "surface/display.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// Settings of simplified().
struct SimplifyOptions {
  /// Largest allowed change of the displayed colour at every removed vertex, in linear display
  /// levels: 1/255 of the exposure's white, per channel, after the exposure and tone curve
  /// (DisplayMapping::toLinear, what glTF's COLOR_0 holds) and before the sRGB encoding. The
  /// colour the simplified mesh shows at a removed vertex's position (its triangle's corner
  /// values interpolated, as a GPU does) differs from the vertex's own by at most this in every
  /// channel. Below the tone curve's knee a linear level is a fixed radiance, so the bound is
  /// one on the luminance error the Gouraud error norm sums. Why the removed vertices: both
  /// meshes' Gouraud fields are piecewise linear and the simplified one interpolates every kept
  /// vertex exactly, so the two agree there, and the removed vertices are where the original
  /// holds values the result may have lost. (Between vertices the difference is piecewise
  /// linear over the overlay of the two triangulations, whose edge crossings the check does not
  /// visit; adding the original triangles' centroids as checks kept more triangles at the same
  /// measured error on the Cornell box.) > 0.
  double tolerance = 1;
  /// The mapping the colours are displayed with (exposure and tone curve).
  DisplayMapping display;
  /// A collapse must keep the surviving vertex within this distance of the plane of every
  /// triangle around the removed one, as a fraction of the bounding-box diagonal (so a vertex
  /// of a surface meeting another at a small angle, e.g. the Cornell red wall's two halves,
  /// cannot slide off its plane).
  double offPlane = 1e-6;
  /// No written triangle may be thinner than this (its height over its longest edge), and no
  /// vertex position of the mesh, any surface's, may lie inside a new edge within this distance:
  /// fractions of the diagonal, the onEdge tolerance of ConformityOptions, so what conformed()
  /// made crack-free stays so.
  double onEdge = 1e-5;
};

/// What simplified() did.
struct SimplifyStats {
  std::size_t trianglesBefore = 0;
  std::size_t trianglesAfter = 0;
  std::size_t verticesBefore = 0;
  std::size_t verticesAfter = 0;
  std::size_t lockedVertices = 0;  ///< on a surface boundary (kept by rule)
  double largestColourChange = 0;  ///< the largest change accepted, linear display levels (<= tolerance)
};

/// A simplified triangle mesh with the surface (connected set of triangles sharing vertices)
/// of each triangle, for measuring it.
struct SimplifiedMesh {
  ExportMesh mesh;
  /// Per triangle of `mesh`: its surface id.
  std::vector<std::uint32_t> triangleSurface;
  /// Per triangle of the input: its surface id (the same ids).
  std::vector<std::uint32_t> inputTriangleSurface;
  /// Per vertex of `mesh`: its index in the input (positions and radiosity are copied from it).
  std::vector<std::uint32_t> sourceVertex;
};

/// Collapses edges of a triangle mesh (triangulated(): every face a triangle) while the
/// displayed colour changes by at most options.tolerance at every removed vertex, cheapest
/// collapse first (OpenMesh DecimaterT; the colour module ranks, ModNormalFlippingT and the
/// geometric checks veto). Half-edge collapses only: no vertex moves, every kept vertex keeps
/// its position and radiosity bit for bit. Every vertex on a surface's boundary (creases,
/// material boundaries, where conformed() put the other side's points) is locked, so both sides
/// of every shared edge keep the same points and the result has no T-junction where the input
/// had none. No triangle flips or degenerates. A triangle's face radiosity is the mean of its
/// corners' (the Gouraud field's mean over it). Lightmap UVs are not carried (throws
/// std::invalid_argument if the input has them). Single-threaded and deterministic. Throws
/// std::invalid_argument for a face that is not a triangle or a tolerance <= 0.
/// Cost: O(n log n) collapses, each O(one-ring samples).
SimplifiedMesh simplified(const ExportMesh& triangles, const SimplifyOptions& options, SimplifyStats* stats = nullptr);

}  // namespace radmesh
