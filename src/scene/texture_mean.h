// Texture means for map_Kd: the average linear colour of an image (PNG, JPEG, TGA, BMP, ...).
#pragma once

#include <array>
#include <cstddef>
#include <istream>
#include <optional>
#include <span>
#include <string>

#include "core/rgb.h"

namespace radmesh::obj {

/// The mean colour of the image in `in`, each channel in [0, 1], averaged in linear light: the
/// 8-bit values are sRGB-encoded, as image editors and exporters write them, and are decoded
/// (IEC 61966-2-1) before averaging, since the mean reflectance that diffuse interreflection
/// needs is a mean of linear values. Alpha is ignored. Reads the formats of stb_image (PNG,
/// JPEG, TGA, BMP, GIF, PSD, HDR, PIC, PNM). Returns nullopt and sets `why` when the data is
/// not an image it can decode. O(pixels).
std::optional<Rgb> meanImageColour(std::istream& in, std::string& why);

/// The same for an encoded image held in memory (a texture embedded in a .glb, say).
std::optional<Rgb> meanImageColour(std::span<const unsigned char> encoded, std::string& why);

/// The mean linear colour of `count` decoded 8-bit sRGB pixels of `stride` bytes each, the red,
/// green and blue bytes at `offsets` within a pixel (Assimp's uncompressed texels are BGRA:
/// stride 4, offsets {2, 1, 0}). Black for count 0. Precondition: pixels holds count·stride
/// bytes. O(count).
Rgb meanSrgbPixels(std::span<const unsigned char> pixels, std::size_t count, std::size_t stride, std::array<std::size_t, 3> offsets);

/// An sRGB-encoded value in [0, 1] decoded to linear light (IEC 61966-2-1).
double srgbToLinear(double encoded);

}  // namespace radmesh::obj
