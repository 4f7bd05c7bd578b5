// PNG output for rendered images (libpng), written atomically.
#pragma once

#include <filesystem>

#include "render/render.h"

namespace radmesh {

/// Writes the image as an 8-bit RGB PNG (sRGB) with io's writePng (libpng's simplified API into
/// memory, then atomically to path): a failure leaves no file. Throws InputError for an
/// unwritable path, std::runtime_error if libpng fails or the image is empty or its pixel
/// buffer has the wrong size. Cost O(pixels).
void writePng(const std::filesystem::path& path, const Image& image);

}  // namespace radmesh
