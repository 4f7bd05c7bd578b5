// How well shaped a written mesh's faces are: the share of faces and of area whose aspect ratio
// (longest side² / area) is above a bound — long thin faces show as streaks under Gouraud.
#pragma once

#include <cstddef>

#include "surface/export_mesh.h"

namespace radmesh {

/// A face's aspect ratio: its longest side squared over its area, where a side runs between
/// corners, so the T-vertices on a side (collinear points where finer neighbours meet it) do
/// not shorten it; a triangle's area counts twice (the parallelogram it halves), so both halves
/// of a k × 1 rectangle score (k² + 1)/k, close to the rectangle's k. 1 for a square and for a
/// right isosceles triangle, 2/√3 ≈ 1.15 for an equilateral one. +inf for a face of zero area.
double faceAspectRatio(const ExportMesh& mesh, std::size_t face);

/// The faces of aspect ratio above a bound.
struct AspectStats {
  double bound = 4;               ///< the issue's: a 4 × 1 quad is the last well-shaped one
  std::size_t faces = 0;          ///< every face
  std::size_t elongatedFaces = 0; ///< of aspect ratio above bound
  double area = 0;                ///< every face's
  double elongatedArea = 0;       ///< theirs
  double faceShare() const { return faces ? static_cast<double>(elongatedFaces) / static_cast<double>(faces) : 0; }
  double areaShare() const { return area > 0 ? elongatedArea / area : 0; }
};

/// AspectStats of every face of the mesh. O(corners).
AspectStats aspectStats(const ExportMesh& mesh, double bound = 4);

}  // namespace radmesh
