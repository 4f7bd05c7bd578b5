// writeExr(): half- or full-float RGB scanline EXR through an AtomicFile stream.
#include "io/exr_writer.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.h"

namespace radmesh {

namespace {

// Names the EXR standard gives meaning to (and the ones every file has): an extra attribute must
// not replace them.
bool isStandardAttribute(const std::string& name) {
  for (const char* reserved : {"channels", "compression", "dataWindow", "displayWindow", "lineOrder", "pixelAspectRatio",
                               "screenWindowCenter", "screenWindowWidth", "tiles", "type", "name", "version", "chunkCount"})
    if (name == reserved) return true;
  return false;
}

/// Writes one image whose channels hold T (half or float), converted from rgb by toT.
template <class T>
void writeChannels(Imf::OStream& stream, Imf::Header& header, Imf::PixelType type, int width, int height,
                   std::span<const float> rgb, T (*toT)(float)) {
  for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(type));
  std::vector<T> pixels(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) pixels[i] = toT(rgb[i]);
  Imf::FrameBuffer frame;
  const std::size_t xStride = 3 * sizeof(T), yStride = xStride * static_cast<std::size_t>(width);
  for (int c = 0; c < 3; ++c) {
    const char* name = c == 0 ? "R" : c == 1 ? "G" : "B";
    frame.insert(name, Imf::Slice(type, reinterpret_cast<char*>(pixels.data() + c), xStride, yStride));
  }
  // numThreads 0: compress in this thread (no process-wide OpenEXR thread pool).
  Imf::OutputFile out(stream, header, /*numThreads=*/0);
  out.setFrameBuffer(frame);
  out.writePixels(height);
}

half toHalf(float v) { return half(std::isnan(v) ? 0.0f : std::clamp(v, -kHalfMax, kHalfMax)); }
float toFloat(float v) {
  constexpr float kMax = std::numeric_limits<float>::max();
  return std::isnan(v) ? 0.0f : std::clamp(v, -kMax, kMax);
}

}  // namespace

HalfOverflow halfOverflow(std::span<const float> rgb) {
  HalfOverflow result;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    bool over = false;
    for (std::size_t c = 0; c < 3; ++c) {
      const float v = rgb[i + c];
      over = over || v > kHalfMax;  // +inf too; NaN (written as 0) is not
      if (std::isfinite(v)) result.largest = std::max(result.largest, v);
    }
    result.texels += over;
  }
  return result;
}

void writeExr(const std::filesystem::path& path, int width, int height, std::span<const float> rgb, const ExrOptions& options) {
  if (width <= 0 || height <= 0 || rgb.size() != 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument(path.string() + ": EXR image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " does not match " + std::to_string(rgb.size()) + " values");
  }
  if (options.floatBits != 16 && options.floatBits != 32)
    throw std::invalid_argument(path.string() + ": EXR channels are 16- or 32-bit floats, not " +
                                std::to_string(options.floatBits));
  for (const auto& [name, value] : options.attributes)
    if (name.empty() || isStandardAttribute(name))
      throw std::invalid_argument(path.string() + ": '" + name + "' cannot be an extra EXR attribute");
  // OpenEXR writes through an Imf::OStream; wrapping the AtomicFile's std::ofstream keeps the
  // temporary-then-rename guarantee of the other writers. Exceptions (Iex::BaseExc derives
  // from std::exception) leave the temporary to AtomicFile's destructor.
  AtomicFile file(path, /*binary=*/true);
  try {
    Imf::StdOFStream stream(file.stream(), path.string().c_str());
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const auto& [name, value] : options.attributes) header.insert(name, Imf::StringAttribute(value));
    if (options.floatBits == 16)
      writeChannels<half>(stream, header, Imf::HALF, width, height, rgb, toHalf);
    else
      writeChannels<float>(stream, header, Imf::FLOAT, width, height, rgb, toFloat);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": writing the EXR failed: " + e.what());
  }
  file.commit();
}

}  // namespace radmesh
