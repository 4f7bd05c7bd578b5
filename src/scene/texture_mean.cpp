// Mean linear colour of a texture image, decoded with stb_image (libstb-dev).
#include "scene/texture_mean.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include <stb_image.h>

namespace radmesh::obj {

double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

Rgb meanSrgbPixels(std::span<const unsigned char> pixels, std::size_t count, std::size_t stride, std::array<std::size_t, 3> offsets) {
  if (count == 0) return {};
  // A lookup table: 256 pow() calls instead of one per texel channel.
  double linear[256];
  for (int v = 0; v < 256; ++v) linear[v] = srgbToLinear(v / 255.0);
  double sum[3] = {0, 0, 0};
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) sum[c] += linear[pixels[stride * i + offsets[c]]];
  const double n = static_cast<double>(count);
  return Rgb{sum[0] / n, sum[1] / n, sum[2] / n};
}

std::optional<Rgb> meanImageColour(std::span<const unsigned char> bytes, std::string& why) {
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    why = bytes.empty() ? "empty file" : "file too large";
    return std::nullopt;
  }
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 3);
  if (!pixels) {
    why = stbi_failure_reason() ? stbi_failure_reason() : "not a readable image";
    return std::nullopt;
  }
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const Rgb mean = meanSrgbPixels({pixels, 3 * n}, n, 3, {0, 1, 2});
  stbi_image_free(pixels);
  return mean;
}

std::optional<Rgb> meanImageColour(std::istream& in, std::string& why) {
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    why = "read error";
    return std::nullopt;
  }
  return meanImageColour(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()), why);
}

}  // namespace radmesh::obj
