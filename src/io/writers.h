// Mesh writers: binary PLY with uchar colours (MeshLab) and linear floats; OBJ with vertex
// colours. Every file is written atomically (temporary file, then rename).
#pragma once

#include <filesystem>
#include <string>

#include "surface/display.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// What a mesh file says beyond the mesh: the length unit its positions are written in.
struct MeshFileOptions {
  /// Every position is multiplied by this as it is written (scene unit -> file unit, e.g.
  /// 0.001 for a scene in mm written in metres). Must be finite and > 0.
  double positionScale = 1;
  /// The unit of the written positions, for the file's header ("mm", "m (assumed)"); empty:
  /// not recorded. One line, no line breaks.
  std::string unit;
  /// Added to every position before the scale (Scene::origin: the file coordinates of a scene
  /// that moveNearOrigin() translated). Must be finite.
  Vec3 positionOffset = Vec3::Zero();
};

/// Binary little-endian PLY: vertex x y z (float), red green blue (uchar, sRGB),
/// radiosity_r/g/b (float, linear); face vertex_indices (uchar count, int indices),
/// red green blue (uchar), radiosity_r/g/b (float). Throws std::runtime_error on I/O failure
/// and leaves no file behind.
/// Also throws std::runtime_error, before creating any file, if the mesh is inconsistent
/// (radiosity counts, face offsets, out-of-range indices, faces with < 3 or > 255 vertices —
/// PLY's uchar list count cannot say more — or more than 2^31−1 vertices for `int` indices).
/// Colours come from display.toSrgb8; a header comment records the exposure and the tone curve
/// ("exposure X on radiance B/pi, tonemap NAME"). Cost O(vertices + face corners), written in 1 MiB
/// chunks.
/// options: positions offset by positionOffset, then scaled by positionScale; a "comment units: <unit>" line when unit is given.
void writePly(const std::filesystem::path& path, const ExportMesh& mesh, const DisplayMapping& display,
              const MeshFileOptions& options = {});

/// OBJ with `v x y z r g b` vertex colours in [0,1] (sRGB-encoded, as viewers expect; display.toSrgb,
/// whose exposure and tone curve a comment line records).
/// Positions are printed with 9 significant digits of their float value (round-trips float);
/// colours with 6 decimals; `f` lines use 1-based indices. Locale-independent. Same error
/// behaviour as writePly.
/// options as writePly ("# units: <unit>").
void writeObj(const std::filesystem::path& path, const ExportMesh& mesh, const DisplayMapping& display,
              const MeshFileOptions& options = {});

/// The material file written beside a lightmapped OBJ: the same path with extension ".mtl".
std::filesystem::path lightmapMtlPath(const std::filesystem::path& objPath);

/// OBJ + MTL of a lightmapped mesh (mesh.lightmapUv one per position, in [0,1]², v = 0 at the
/// top of the image). The OBJ has `mtllib <stem>.mtl`, `usemtl radmesh_lightmap`, `v x y z r g b`
/// (sRGB colours as writeObj), `vt u 1-v` (OBJ's v points up) and `f a/a b/b c/c` (one vt per
/// v, same index). The MTL (lightmapMtlPath) defines radmesh_lightmap with `Kd 1 1 1`,
/// `illum 0` (no lighting: the texture is the lighting) and `map_Kd <textureReference>` — the
/// lightmap image's path relative to the OBJ's directory (radmesh: the sRGB PNG, which OBJ
/// viewers load; a comment says what it holds); hdrReference, when given, names the linear EXR
/// in a comment. Both files are written atomically; if the OBJ fails, the MTL is removed again.
/// Throws like writeObj, and std::runtime_error if the UVs are missing, outside [0,1] or a
/// reference is empty (hdrReference may be) or contains a line break.
void writeObjWithLightmap(const std::filesystem::path& objPath, const ExportMesh& mesh, const DisplayMapping& display,
                          const std::string& textureReference, const MeshFileOptions& options = {},
                          const std::string& hdrReference = {});

namespace detail {
/// Throws std::runtime_error("<context>: ...") unless options.positionScale is finite and > 0,
/// options.positionOffset is finite
/// and options.unit is one line.
void checkMeshFileOptions(const MeshFileOptions& options, const std::string& context);
}  // namespace detail

}  // namespace radmesh
