// PLY reader for radmesh's own output: exactly the binary layout writePly produces, nothing else.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "surface/display.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// A mesh read back from a radmesh PLY: geometry and linear radiosity as an ExportMesh, plus
/// the file's 8-bit sRGB colours (one per vertex, one per face).
struct PlyMesh {
  ExportMesh mesh;  ///< positions, vertexRadiosity, faces, faceRadiosity (lightmapUv empty)
  std::vector<std::array<std::uint8_t, 3>> vertexColour;
  std::vector<std::array<std::uint8_t, 3>> faceColour;
  /// The display exposure from writePly's "comment ... exposure X ..." line, if present.
  std::optional<double> exposure;
  /// The tone curve from the same line's "tonemap NAME", if present and known (PLYs written
  /// before radmesh had tone curves carry none: their colours were clipped).
  std::optional<ToneCurve> tonemap;
};

/// Reads a PLY in the layout writePly writes: `format binary_little_endian 1.0`, any comments,
/// `element vertex N` with float x y z, uchar red green blue, float radiosity_r/g/b, then
/// `element face M` with `list uchar int vertex_indices`, uchar red green blue, float
/// radiosity_r/g/b, in that order. Anything else (ASCII or big-endian PLY, other elements or
/// properties, a truncated body, trailing bytes, faces with < 3 vertices or out-of-range
/// indices) throws InputError naming the file (and the header line or the element) and what
/// is expected. Cost O(file size); the whole file is read into memory.
PlyMesh readPly(const std::filesystem::path& path);

}  // namespace radmesh
