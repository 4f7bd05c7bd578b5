// PNG writer for rendered images: io's PNG encoder (the one libpng user), written atomically.
#include "render/png_writer.h"

#include <stdexcept>
#include <string>

#include "io/png_writer.h"

namespace radmesh {

void writePng(const std::filesystem::path& path, const Image& image) {
  if (image.width < 1 || image.height < 1) throw std::runtime_error(path.string() + ": cannot write an empty image");
  writePng(path, image.width, image.height, image.rgb);
}

}  // namespace radmesh
