// Lightmap atlas: one chart per input patch, texels baked from the refined mesh's continuous
// (vertex-interpolated) radiosity, with gutters dilated from the charts so filtering cannot bleed.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.h"
#include "mesh/radiosity_mesh.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// How to lay out and bake a lightmap.
struct LightmapOptions {
  /// World units per texel (> 0), or 0 for automatic: the smallest texel size (to about 1%)
  /// at which the atlas's longer side is at most targetSize texels.
  double texelSize = 0;
  /// Longer atlas side aimed at by the automatic texel size, texels (>= 16).
  int targetSize = 1024;
  /// Gutter width around every chart, texels (>= 1). 2 keeps bilinear filtering and the first
  /// mipmap level from reading another chart.
  int padding = 2;
  /// Largest atlas side accepted, texels; a larger layout throws InputError. 8192² texels
  /// take ~1.4 GB while baking (21 bytes each: float RGB, kind, owner, dilation source).
  int maxSize = 8192;
  /// Worker threads for baking (0: all cores). The result does not depend on it.
  int threads = 0;
  /// Vertex radiosity to bake, one per OpenMesh vertex, as RadiosityMesh::toExportMesh()
  /// takes it (e.g. from gatherVertexRadiosity()); empty: the area-weighted leaf averages.
  std::span<const Rgb> vertexRadiosity;
};

/// Shape of a chart in the atlas. A quad patch fills an axis-aligned rectangle through its
/// bilinear parametrisation; a triangle fills the half of a rectangle below/above its diagonal
/// (two triangles share one rectangle cell, split along the diagonal, with a gutter between).
enum class ChartShape : std::uint8_t { kQuad, kTriangle };

/// One patch's chart. Texel space: texel (i, j) covers [i, i+1] × [j, j+1], j = 0 is the
/// first scanline of the image (top). A patch point with chart parameters (s, t) lies at
/// origin + s·uAxis + t·vAxis. Quads: s, t ∈ [0,1], corner k at (s,t) = (0,0), (1,0), (1,1),
/// (0,1), bilinear in between. Triangles: s, t ≥ 0, s + t ≤ 1, affine: corner a (the one whose
/// angle is closest to 90°) at the origin, b (next counter-clockwise) at s = 1, c at t = 1.
/// Legs are rounded up to whole texels, so one texel step along either axis moves at most
/// texelSize in the world (quads: along the longer of the two opposite edges).
struct LightmapChart {
  std::uint32_t patch = 0;
  ChartShape shape = ChartShape::kQuad;
  std::array<int, 3> triangleCorners{0, 1, 2};  ///< patch corner indices of a, b, c (triangles)
  Vec2 origin = Vec2::Zero();                   ///< texel space, integer valued
  Vec2 uAxis = Vec2::Zero();                    ///< (±width, 0), texels
  Vec2 vAxis = Vec2::Zero();                    ///< (0, ±height), texels
  /// Texels this chart owns (its own and its gutter): [x0, x1) × [y0, y1). The two triangles
  /// of one cell share the box and split it by distance (see Lightmap::owner).
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// What each texel holds.
enum class TexelKind : std::uint8_t { kUnused = 0, kChart = 1, kGutter = 2 };

/// A baked lightmap and the mesh that uses it.
struct Lightmap {
  int width = 0, height = 0;
  double texelSize = 0;  ///< world units per texel (the requested or automatic value)
  int padding = 0;       ///< gutter texels around each chart
  /// Linear radiosity (same units as ExportMesh::vertexRadiosity), 3 floats (r, g, b) per
  /// texel, row-major, row 0 = top scanline. Unused texels are 0.
  std::vector<float> texels;
  std::vector<TexelKind> kind;        ///< per texel
  std::vector<std::int32_t> owner;    ///< chart index per texel (chart or gutter), -1 if unused
  std::vector<LightmapChart> charts;  ///< one per input patch, in patch order
  /// Triangles of the refined mesh, each leaf's exactly as triangulated() writes them (its
  /// polygon fanned from the area centroid, T-vertices kept, other surfaces' vertices on fan
  /// edges inserted), vertices duplicated per chart, lightmapUv filled:
  /// uv = texel-space point / (width, height), so (0,0) is the top-left corner of the image
  /// (the glTF convention; OBJ's vt flips v).
  ExportMesh mesh;
  std::vector<std::uint32_t> faceChart;  ///< chart of each mesh face
  std::size_t chartTexels = 0, gutterTexels = 0;
};

/// Lays out one chart per patch, bakes every chart texel (centre) from the Gouraud
/// interpolation of the leaf vertex radiosity at its world point — the leaf polygon fanned from
/// its area centroid, whose value is the mean of its vertices — and fills each chart's gutter
/// from its nearest chart texel. Charts are shelf-packed (tallest first) into a near-square
/// atlas. Preconditions: radiosity stored on the mesh (storeRadiosity). Throws InputError when
/// the options are out of range or the layout exceeds maxSize. Cost O(texels · depth + leaves).
Lightmap buildLightmap(const RadiosityMesh& mesh, const LightmapOptions& options);

/// Chart parameters (s, t) of world point p on the chart's patch (p projected onto it); for
/// quads the inverse of the bilinear map (Newton, to ~1e-12), clamped to the patch.
Vec2 chartParameters(const RadiosityMesh& mesh, const LightmapChart& chart, const Vec3& p);
/// World point of chart parameters (s, t).
Vec3 chartPoint(const RadiosityMesh& mesh, const LightmapChart& chart, const Vec2& st);

}  // namespace radmesh
