// OpenEXR output (the only OpenEXR code in radmesh): linear half-float RGB images.
#pragma once

#include <filesystem>
#include <span>

namespace radmesh {

/// Writes a linear RGB image as a scanline OpenEXR file: half-float R, G, B channels, ZIP
/// compression (lossless), row 0 first (INCREASING_Y, the top of the image). rgb holds
/// 3·width·height floats, row-major. Values above the largest finite half (65504) are clamped
/// to it and NaN becomes 0, so the file holds no inf/NaN. Written atomically (temporary file,
/// then rename); throws std::runtime_error on I/O failure, and std::invalid_argument before
/// creating any file if the sizes disagree or width/height are not positive.
/// Cost O(width·height), one conversion buffer of 8 bytes per texel.
void writeExr(const std::filesystem::path& path, int width, int height, std::span<const float> rgb);

}  // namespace radmesh
