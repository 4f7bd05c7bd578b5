// PNG output (the only libpng code in radmesh): 8-bit sRGB RGB images, in memory or as files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace radmesh {

/// The PNG encoding of an 8-bit RGB image (rows top first, 3 bytes per pixel, sRGB: the file
/// carries an sRGB chunk), through libpng's simplified API. Throws std::runtime_error if the
/// image is empty, rgb is not width·height·3 bytes, or libpng fails. Cost O(pixels).
std::vector<unsigned char> encodePng(int width, int height, std::span<const std::uint8_t> rgb);

/// encodePng() written atomically to path (core/atomic_file.h): a failure leaves no file.
/// Throws InputError for an unwritable path, std::runtime_error as encodePng.
void writePng(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> rgb);

}  // namespace radmesh
