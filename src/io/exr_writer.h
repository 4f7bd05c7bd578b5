// OpenEXR output (the only OpenEXR code in radmesh): linear RGB images, half or full float.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace radmesh {

/// The largest finite half-float value: what a half-float EXR channel can hold.
inline constexpr float kHalfMax = 65504.0f;

/// How writeExr stores the image.
struct ExrOptions {
  /// 16: half-float channels (the default: half the size, what engines expect of lightmaps);
  /// 32: full float, for values beyond kHalfMax. Nothing else is allowed.
  int floatBits = 16;
  /// Extra header attributes, name -> text (OpenEXR string attributes), e.g. the exposure.
  std::vector<std::pair<std::string, std::string>> attributes;
};

/// Texels of an RGB image with a channel above kHalfMax (they clip in a half-float EXR), and
/// the largest finite channel value of the whole image (0 for an empty one). O(values).
struct HalfOverflow {
  std::uint64_t texels = 0;
  float largest = 0;
};
HalfOverflow halfOverflow(std::span<const float> rgb);

/// Writes a linear RGB image as a scanline OpenEXR file: R, G, B channels of options.floatBits,
/// ZIP compression (lossless), row 0 first (INCREASING_Y, the top of the image), and
/// options.attributes as string attributes. rgb holds 3·width·height floats, row-major. NaN
/// becomes 0; half-float values above 65504 are clamped to it and float ones to the largest
/// float, so the file holds no inf/NaN. Written atomically (temporary file, then rename); throws
/// std::runtime_error on I/O failure, and std::invalid_argument before creating any file if the
/// sizes disagree, width/height are not positive, floatBits is not 16 or 32, or an attribute
/// name is empty or a standard attribute's. Cost O(width·height), one conversion buffer of 6 or
/// 12 bytes per texel.
void writeExr(const std::filesystem::path& path, int width, int height, std::span<const float> rgb,
              const ExrOptions& options = {});

}  // namespace radmesh
