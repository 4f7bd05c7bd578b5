// Mean linear colour of a texture image, decoded with stb_image (libstb-dev).
#include "scene/texture_mean.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include <stb_image.h>

namespace radmesh::obj {
namespace {

double srgbToLinear(int v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

}  // namespace

std::optional<Rgb> meanImageColour(std::istream& in, std::string& why) {
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    why = "read error";
    return std::nullopt;
  }
  if (bytes.empty() || bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    why = bytes.empty() ? "empty file" : "file too large";
    return std::nullopt;
  }
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<int>(bytes.size()), &w,
                                                &h, &channels, 3);
  if (!pixels) {
    why = stbi_failure_reason() ? stbi_failure_reason() : "not a readable image";
    return std::nullopt;
  }
  // A lookup table: 256 pow() calls instead of one per texel channel.
  double linear[256];
  for (int v = 0; v < 256; ++v) linear[v] = srgbToLinear(v);
  double sum[3] = {0, 0, 0};
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) sum[c] += linear[pixels[3 * i + c]];
  stbi_image_free(pixels);
  const double count = static_cast<double>(n);
  return Rgb{sum[0] / count, sum[1] / count, sum[2] / count};
}

}  // namespace radmesh::obj
