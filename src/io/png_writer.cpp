// PNG writer: libpng's simplified write API into memory, then one atomic file write.
#include "io/png_writer.h"

#include <png.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "core/atomic_file.h"

namespace radmesh {

std::vector<unsigned char> encodePng(int width, int height, std::span<const std::uint8_t> rgb) {
  if (width < 1 || height < 1) throw std::runtime_error("cannot encode an empty image as PNG");
  if (rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw std::runtime_error("PNG: the pixel buffer does not hold width x height RGB pixels");
  // The simplified API reports errors through png_image::message instead of longjmp, so no
  // setjmp is needed around C++ objects. Its default colour space for 8-bit data is sRGB, and
  // it writes an sRGB chunk saying so.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(width);
  png.height = static_cast<png_uint_32>(height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png, size, 0, rgb.data(), 0, nullptr))
    throw std::runtime_error(std::string("libpng cannot encode the image: ") + png.message);
  std::vector<unsigned char> bytes(size);
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, rgb.data(), 0, nullptr))
    throw std::runtime_error(std::string("libpng cannot encode the image: ") + png.message);
  png_image_free(&png);
  bytes.resize(size);
  return bytes;
}

void writePng(const std::filesystem::path& path, int width, int height, std::span<const std::uint8_t> rgb) {
  std::vector<unsigned char> bytes;
  try {
    bytes = encodePng(width, height, rgb);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  AtomicFile out(path, /*binary=*/true);
  out.stream().write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.commit();
}

}  // namespace radmesh
