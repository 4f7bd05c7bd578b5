// Texture means for map_Kd: the average linear colour of an image (PNG, JPEG, TGA, BMP, ...).
#pragma once

#include <istream>
#include <optional>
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

}  // namespace radmesh::obj
