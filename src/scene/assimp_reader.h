// glTF 2.0, FBX, COLLADA, 3DS and PLY scenes read through Assimp into planar triangle patches.
#pragma once

#include <filesystem>
#include <span>
#include <string_view>

#include "scene/lighting.h"
#include "scene/scene.h"

namespace radmesh {

/// The file extensions (lower case, with the dot) readAssimp reads: .gltf .glb .fbx .dae .3ds .ply.
std::span<const std::string_view> assimpSceneExtensions();

/// Reads a scene file through Assimp (libassimp, which never prints: its logger stays off).
///
/// Geometry: every mesh a node of the scene tree holds, with the node's world transform applied
/// (a mirroring transform, determinant < 0, has its triangles' winding reversed so the normal
/// keeps pointing to the lit side); polygons are triangulated (aiProcess_Triangulate), points
/// and lines are skipped with one warning, degenerate triangles (area <= kDegenerateArea ×
/// diameter²) with one warning. Every patch is a triangle. Corners with the same world position
/// in one mesh share a scene position under the OBJ reader's rule (same material, normals within
/// ~2.6°: obj::VertexSharing), so shared edges stay shared inside a smooth surface and never
/// across a crease.
///
/// Materials (one per material faces use, named as in the file; an unnamed glTF material is
/// "materials[i]", a repeated name gets " (i)" appended, i its index in the file):
/// - ρ = the diffuse colour (glTF baseColorFactor, else Assimp's diffuse colour) × the mean
///   linear colour of the base colour / diffuse texture (a file beside the model or embedded,
///   as in a .glb); a channel >= 1 is clamped to kMaxReflectance (one warning).
/// - Emitted radiance Le = the emissive colour × its strength (glTF emissiveFactor ×
///   KHR_materials_emissive_strength), read in the unit MTL Ke is read in: Material::emission
///   E = π·Le.
/// - A mesh without a material (glTF: none given; Assimp's unnamed or "DefaultMaterial") gets
///   kDefaultMaterialName, ρ = kDefaultReflectance grey (one warning). A PLY mesh with vertex
///   colours gets the material "vertex-colours" instead, ρ = the mean of its vertex colours
///   (taken as sRGB-encoded, decoded to linear light before averaging).
///
/// Units: glTF is metres (its specification), COLLADA metres too (Assimp scales its <unit> to
/// metres), FBX the file's UnitScaleFactor when that is one of lengthUnits(); 3DS and PLY unset.
/// Cameras: every perspective camera, at its node's world transform (Scene::cameras, in the
/// file's order); orthographic ones are skipped with a warning.
///
/// `lighting` is applied as the OBJ reader applies it (applyLighting); a scene with no emitting
/// face and no sky is an error naming --emission and --sky.
///
/// A glTF file is parsed and its accessors checked before Assimp reads it (gltf::Document:
/// Assimp 5.2 drops a triangle with an out-of-range index silently, and crashes on some broken
/// accessors and .glb chunks): a bad index is refused naming its mesh, primitive, value and
/// position.
///
/// Throws InputError naming the file for: a missing or unreadable file, anything Assimp cannot
/// parse (its message quoted), what the glTF check finds, an index out of range, a non-finite
/// or too large (> kMaxCoordinate) position, a negative or non-finite colour, a file with no
/// triangles. Cost O(file size + triangles · corner uses) plus Assimp's parse.
Scene readAssimp(const std::filesystem::path& path, const SceneLighting& lighting = {});

}  // namespace radmesh
