// glTF 2.0 binary (.glb) writer for real-time display: baked linear vertex colours on an
// unlit material, optional lightmap UVs. The only tinygltf code in radmesh.
#pragma once

#include <filesystem>
#include <span>

#include "io/writers.h"
#include "surface/display.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// Writes `triangles` as one glTF 2.0 binary file: one scene, one node, one mesh with one
/// TRIANGLES primitive whose attributes are
///   POSITION   float VEC3, with the accessor min/max the spec requires;
///   NORMAL     float VEC3, per vertex: the area-weighted mean of the incident triangles' face
///              normals, normalised (vertices are shared only within one surface, so this is
///              that surface's normal; an unreferenced vertex gets +z so every normal is unit);
///   COLOR_0    float VEC3, LINEAR display values display.toLinear(B) in [0, 1]: exposure · B/π
///              through the tone curve (glTF vertex colours are linear — the viewer applies the
///              sRGB curve, unlike PLY/OBJ);
///   TEXCOORD_1 float VEC2 from triangles.lightmapUv, only when that is non-empty (lightmap UVs
///              on the second set, where engines look for them), and TEXCOORD_0 a copy of it
///              (glTF forbids a TEXCOORD_1 without a TEXCOORD_0);
/// and UNSIGNED_INT indices. Its material has baseColorFactor 1, metallic 0, roughness 1 and
/// the KHR_materials_unlit extension (declared in extensionsUsed, not required), so viewers
/// show the baked colours as they are and others fall back to a plain diffuse surface.
/// asset.extras.radmesh_display records the exposure and the tone curve ("tonemap").
/// Throws std::runtime_error, before creating any file, if the mesh is inconsistent (see
/// writePly), a face is not a triangle, lightmapUv is neither empty nor one per vertex, or the
/// mesh is too large for one glTF buffer (2^32 − 1 bytes); and on I/O failure, leaving no file.
/// Written atomically (temporary file, then rename). Cost O(vertices + triangles); the whole
/// binary chunk is built in memory (36 bytes per vertex, 52 with UVs, + 12 per triangle) before writing.
/// options: positions (and their min/max) are scaled by positionScale — glTF's unit is the metre,
/// so a scene in mm is written with 0.001 — and the unit, when given, is recorded as
/// asset.extras.radmesh_units.
/// lightmapPng, when not empty, is the lightmap as an sRGB PNG file's bytes (exposure and tone
/// curve baked in; rows top first, as TEXCOORD_1 addresses them). It is embedded in the BIN chunk
/// as image 0 (image/png) with a bilinear, clamped sampler, and becomes the material's
/// baseColorTexture with texCoord 1; COLOR_0 is then left out, since glTF multiplies the base
/// colour by it. Needs lightmapUv (std::runtime_error otherwise, or if the bytes are not a PNG).
void writeGlb(const std::filesystem::path& path, const ExportMesh& triangles, const DisplayMapping& display,
              const MeshFileOptions& options = {}, std::span<const unsigned char> lightmapPng = {});

}  // namespace radmesh
