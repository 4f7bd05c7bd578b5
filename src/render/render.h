// Ray-cast images of a lit mesh, as in the paper's figures: the refined mesh as a wireframe over
// flat face colours, and the Gouraud-shaded solution. Pinhole camera, Embree closest hits.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "surface/display.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// An 8-bit sRGB image, rows from top to bottom, 3 bytes (r, g, b) per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width · height · 3 bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0) {}
  /// Pixel (x, y), x from the left, y from the top. Precondition: inside the image.
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// What to draw.
enum class RenderMode {
  Wireframe,  ///< each face's own sRGB colour, flat, with its polygon edges as dark lines
  Gouraud,    ///< vertex radiosity interpolated across each face, then exposure and sRGB
};

/// The mesh to render: a polygon mesh with linear vertex radiosity (for Gouraud) and one
/// 8-bit sRGB colour per face (for the flat wireframe image).
struct RenderMesh {
  ExportMesh mesh;                                      ///< faces convex, counter-clockwise
  std::vector<std::array<std::uint8_t, 3>> faceColour;  ///< one per face
  DisplayMapping display;                               ///< exposure for the Gouraud image
};

/// Image settings.
struct RenderOptions {
  int width = 512;   ///< pixels, >= 1
  int height = 512;  ///< pixels, >= 1
  RenderMode mode = RenderMode::Wireframe;
  /// Rays per pixel along each axis (n × n rays, averaged in linear sRGB-byte space): 2 gives
  /// smooth wireframe lines. >= 1.
  int supersample = 2;
  /// A pixel is on a line when the hit point is within lineWidth/2 pixel footprints of one of
  /// its face's edges (footprint = hit distance × 2·tan(fov/2) / height).
  double lineWidth = 1.25;
  std::array<std::uint8_t, 3> lineColour{24, 24, 24};
  int threads = 0;  ///< worker threads over image rows; 0: all cores. The image does not depend on it.
};

/// Renders the mesh from the camera. Every face is split into its PolygonFan's triangles for
/// Embree (surface/polygon_fan.h: polygons fanned from their area centroid, whose radiosity is
/// the mean of the face's vertex radiosities — exactly the triangles triangulated() exports),
/// and the Gouraud image interpolates within them as the exported files do. Faces must be
/// convex, so no fan triangle is degenerate.
/// A ray that escapes gives black; a hit on a face's back side (unlit: radiosity is one-sided)
/// gives black too. Throws InputError if the mesh is inconsistent (colour or radiosity counts,
/// indices) or options are out of range. Cost: one Embree build over the fan triangles, then
/// width · height · supersample² closest-hit rays.
Image render(const RenderMesh& mesh, const Camera& camera, const RenderOptions& options);

}  // namespace radmesh
