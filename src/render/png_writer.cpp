// PNG writer: libpng's simplified write API into memory, then one atomic file write.
#include "render/png_writer.h"

#include <png.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"

namespace radmesh {

void writePng(const std::filesystem::path& path, const Image& image) {
  const std::string file = path.string();
  if (image.width < 1 || image.height < 1) throw std::runtime_error(file + ": cannot write an empty image");
  if (image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw std::runtime_error(file + ": image buffer does not hold width x height RGB pixels");

  // The simplified API reports errors through png_image::message instead of longjmp, so no
  // setjmp is needed around C++ objects.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png, size, 0, image.rgb.data(), 0, nullptr))
    throw std::runtime_error(file + ": libpng cannot encode the image: " + png.message);
  std::vector<char> bytes(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), 0, nullptr))
    throw std::runtime_error(file + ": libpng cannot encode the image: " + png.message);
  png_image_free(&png);

  AtomicFile out(path, /*binary=*/true);
  out.stream().write(bytes.data(), static_cast<std::streamsize>(size));
  out.commit();
}

}  // namespace radmesh
