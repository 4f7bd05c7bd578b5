// Wavefront OBJ + MTL reader: turns polygons into planar patches, with file:line errors.
#pragma once

#include <filesystem>
#include <functional>
#include <istream>
#include <memory>
#include <string>

#include "scene/lighting.h"
#include "scene/scene.h"

namespace radmesh {

/// Opens a file named by `mtllib` or `map_Kd` (binary); returns nullptr when it cannot be opened.
using MtlOpener = std::function<std::unique_ptr<std::istream>(const std::string& name)>;

/// Supported OBJ: `v x y z` (optionally followed by an r g b vertex colour, ignored; each
/// coordinate within ±1e15 so areas and the outputs' float positions stay finite), `vt`, `vn`
/// (checked and ignored), `f` with any number of corners in the forms v, v/vt, v//vn, v/vt/vn,
/// positive or negative (relative) indices, `usemtl`, `mtllib` (one or more files, anywhere in
/// the file), `o`, `g`, `s` (ignored), `#` comments, CRLF line endings, a UTF-8 byte-order
/// mark. UTF-16 and UTF-32 files are refused, saying so. Other statements (`l`, `p`, ...) are
/// ignored with one aggregated warning. A comment `# radmesh camera px py pz dx dy dz ux uy uz
/// vfov_degrees` adds a Camera (direction and up normalised).
///
/// Supported MTL: `newmtl` (an empty name too), `Kd` (diffuse reflectance ρ, 1 or 3 numbers,
/// each >= 0), `map_Kd` (ρ = Kd × the texture's mean linear colour, Kd 1 when absent; an
/// unreadable texture is one warning and Kd is used alone), `Ke` (EMITTED RADIANCE Le, 1 or 3
/// numbers, each in [0, 1e20], the largest 0 or >= 1e-20 so radiosity stays inside float range
/// in the outputs). Material::emission is the emitted radiosity E = π · Ke (a Lambertian emitter
/// of radiance Le has exitance π·Le). A material without Kd has ρ = 0; without Ke it does not
/// emit. A ρ channel >= 1 is clamped to 0.95 (one warning for all). Other MTL keys are ignored.
/// Faces before any `usemtl` get the material "radmesh-default" and faces of a `usemtl` name no
/// library defines a material of that name, both ρ = 0.5 grey without emission (one warning
/// each). A missing `mtllib` file is an error unless a .mtl of the same name (or named after
/// the OBJ) lies beside it, which is then read with a warning.
/// Scene::materials holds the materials named by `usemtl` (and the default), in order of first
/// use.
///
/// Every kept polygon becomes one patch (a triangle, or a planar convex quad); a polygon that is
/// non-planar (a corner further than 1e-4 × its diameter from the best-fit plane), non-convex
/// or has more than 4 corners is split into triangles by ear clipping, which also handles
/// concave polygons and keyhole polygons (a hole joined by a bridge edge walked twice).
/// Corners are shared between patches only when they come from the same OBJ vertex, have the
/// same material and normals with dot > 0.999; otherwise the position is duplicated, so
/// Scene::positions is not the OBJ `v` list. A scene without faces is an error.
///
/// `lighting` is applied once the materials are known (applyLighting in scene/lighting.h: the
/// named materials' emission replaced, Scene::sky set); then a scene with no face using an
/// emitting material and no sky is an error whose message names --emission and --sky.
///
/// Parses OBJ text. objName is used in error messages; mtllib names and map_Kd textures are
/// opened by openMtl (relative to the OBJ's folder). Throws InputError (file:line, what is
/// wrong and what is allowed) on bad input; degenerate faces are skipped, non-planar or
/// >4-sided polygons are split into triangles, each with one aggregated warning in
/// Scene::warnings.
Scene parseObj(std::istream& obj, const std::string& objName, const MtlOpener& openMtl, const SceneLighting& lighting = {});

/// Reads an OBJ file from disk; material libraries are looked up next to it.
Scene readObj(const std::filesystem::path& path, const SceneLighting& lighting = {});

}  // namespace radmesh
