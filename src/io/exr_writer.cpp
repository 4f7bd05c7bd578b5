// writeExr(): half-float RGB scanline EXR through an AtomicFile stream.
#include "io/exr_writer.h"

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStdIO.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"

namespace radmesh {

void writeExr(const std::filesystem::path& path, int width, int height, std::span<const float> rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument(path.string() + ": EXR image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " does not match " + std::to_string(rgb.size()) + " values");
  }
  constexpr float kHalfMax = 65504.0f;
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    auto toHalf = [&](float v) { return half(std::isnan(v) ? 0.0f : std::clamp(v, -kHalfMax, kHalfMax)); };
    pixels[i] = Imf::Rgba(toHalf(rgb[3 * i]), toHalf(rgb[3 * i + 1]), toHalf(rgb[3 * i + 2]), half(1.0f));
  }
  // OpenEXR writes through an Imf::OStream; wrapping the AtomicFile's std::ofstream keeps the
  // temporary-then-rename guarantee of the other writers. Exceptions (Iex::BaseExc derives
  // from std::exception) leave the temporary to AtomicFile's destructor.
  AtomicFile file(path, /*binary=*/true);
  try {
    Imf::StdOFStream stream(file.stream(), path.string().c_str());
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    // numThreads 0: compress in this thread (no process-wide OpenEXR thread pool).
    Imf::RgbaOutputFile out(stream, header, Imf::WRITE_RGB, /*numThreads=*/0);
    out.setFrameBuffer(pixels.data(), 1, static_cast<std::size_t>(width));
    out.writePixels(height);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": writing the EXR failed: " + e.what());
  }
  file.commit();
}

}  // namespace radmesh
