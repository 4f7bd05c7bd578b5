// Reads back the binary PLY that writePly produces (for `radmesh render`), refusing any other layout.
#include "io/ply_reader.h"

#include <bit>
#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>

#include "core/error.h"

namespace radmesh {
namespace {

// The property lines writePly writes, in order, after each element line.
constexpr std::string_view kVertexProperties[] = {
    "property float x",           "property float y",           "property float z",
    "property uchar red",         "property uchar green",       "property uchar blue",
    "property float radiosity_r", "property float radiosity_g", "property float radiosity_b"};
constexpr std::string_view kFaceProperties[] = {"property list uchar int vertex_indices",
                                                "property uchar red",
                                                "property uchar green",
                                                "property uchar blue",
                                                "property float radiosity_r",
                                                "property float radiosity_g",
                                                "property float radiosity_b"};
constexpr std::string_view kLayout = " (radmesh render reads only the binary PLY that radmesh refine writes)";

// Walks the header line by line, counting lines for the error messages.
class HeaderReader {
 public:
  HeaderReader(const std::string& file, std::string_view bytes) : file_(file), bytes_(bytes) {}

  // The next line without its '\n'; fails if the header ends without one.
  std::string_view next() {
    const std::size_t end = bytes_.find('\n', position_);
    ++line_;
    if (end == std::string_view::npos) fail("the header ends before end_header");
    std::string_view text = bytes_.substr(position_, end - position_);
    position_ = end + 1;
    if (!text.empty() && text.back() == '\r') fail("header line ends in CR-LF; radmesh writes '\\n' line ends");
    return text;
  }
  void expect(std::string_view text, std::string_view wanted) {
    if (text != wanted) fail("expected '" + std::string(wanted) + "', got '" + std::string(text.substr(0, 80)) + "'");
  }
  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_, line_, message + std::string(kLayout)); }
  std::size_t position() const { return position_; }

 private:
  const std::string& file_;
  std::string_view bytes_;
  std::size_t position_ = 0;
  std::size_t line_ = 0;
};

// Parses "element NAME COUNT" for the given name.
std::size_t elementCount(HeaderReader& header, std::string_view text, std::string_view name) {
  const std::string prefix = "element " + std::string(name) + " ";
  if (text.substr(0, prefix.size()) != prefix)
    header.fail("expected 'element " + std::string(name) + " COUNT', got '" + std::string(text.substr(0, 80)) + "'");
  const std::string_view digits = text.substr(prefix.size());
  std::size_t count = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), count);
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty())
    header.fail("element " + std::string(name) + " count '" + std::string(digits.substr(0, 40)) +
                "' is not a non-negative integer");
  return count;
}

// Little-endian reads from the body with bounds checks that name the element being read.
class BodyReader {
 public:
  BodyReader(const std::string& file, std::string_view bytes, std::size_t position)
      : file_(file), bytes_(bytes), position_(position) {}

  void need(std::size_t n, const char* element, std::size_t index) {
    if (bytes_.size() - position_ < n)
      throw InputError(
          file_, 0,
          std::string("truncated: the file ends inside ") + element + " " + std::to_string(index) + std::string(kLayout));
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(bytes_[position_++]); }
  std::uint32_t u32() {
    std::uint32_t v;
    std::memcpy(&v, bytes_.data() + position_, 4);
    position_ += 4;
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    return v;
  }
  float f32() { return std::bit_cast<float>(u32()); }
  std::size_t remaining() const { return bytes_.size() - position_; }

 private:
  const std::string& file_;
  std::string_view bytes_;
  std::size_t position_;
};

void colourAndRadiosity(BodyReader& body, std::array<std::uint8_t, 3>& colour, Rgb& radiosity) {
  for (auto& c : colour) c = body.u8();
  radiosity.r = body.f32();
  radiosity.g = body.f32();
  radiosity.b = body.f32();
}

}  // namespace

PlyMesh readPly(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot open the PLY file");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(file, 0, "read error");

  HeaderReader header(file, bytes);
  PlyMesh result;
  header.expect(header.next(), "ply");
  header.expect(header.next(), "format binary_little_endian 1.0");
  std::string_view line = header.next();
  while (line.substr(0, 8) == "comment ") {
    // writePly: "comment red/green/blue: sRGB 8-bit, exposure X on radiance B/pi; ..."
    constexpr std::string_view key = "exposure ";
    if (const std::size_t at = line.find(key); at != std::string_view::npos) {
      const std::string_view rest = line.substr(at + key.size());
      double value = 0;
      const auto [end, error] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
      if (error == std::errc() && value > 0 && value < std::numeric_limits<double>::infinity()) result.exposure = value;
    }
    // "..., tonemap NAME; ..." (files from before the tone curve have none: they were clipped).
    constexpr std::string_view curveKey = "tonemap ";
    if (const std::size_t at = line.find(curveKey); at != std::string_view::npos) {
      const std::string_view rest = line.substr(at + curveKey.size());
      result.tonemap = toneCurveFromName(rest.substr(0, rest.find_first_of("; ")));
    }
    line = header.next();
  }
  const std::size_t vertexCount = elementCount(header, line, "vertex");
  for (std::string_view wanted : kVertexProperties) header.expect(header.next(), wanted);
  const std::size_t faceCount = elementCount(header, header.next(), "face");
  for (std::string_view wanted : kFaceProperties) header.expect(header.next(), wanted);
  header.expect(header.next(), "end_header");

  // Each vertex is 3 floats, 3 bytes, 3 floats; check the size before allocating from counts.
  constexpr std::size_t kVertexBytes = 27;
  BodyReader body(file, bytes, header.position());
  if (vertexCount > body.remaining() / kVertexBytes)
    throw InputError(file, 0,
                     "truncated: the header announces " + std::to_string(vertexCount) + " vertices but the file holds at most " +
                         std::to_string(body.remaining() / kVertexBytes) + std::string(kLayout));
  ExportMesh& mesh = result.mesh;
  mesh.positions.resize(vertexCount);
  mesh.vertexRadiosity.resize(vertexCount);
  result.vertexColour.resize(vertexCount);
  for (std::size_t v = 0; v < vertexCount; ++v) {
    Vec3& p = mesh.positions[v];
    p.x() = body.f32();
    p.y() = body.f32();
    p.z() = body.f32();
    colourAndRadiosity(body, result.vertexColour[v], mesh.vertexRadiosity[v]);
  }
  // The smallest face is a count byte, 3 indices, 3 colour bytes and 3 floats: 28 bytes.
  if (faceCount > body.remaining() / 28)
    throw InputError(file, 0,
                     "truncated: the header announces " + std::to_string(faceCount) + " faces but the file holds at most " +
                         std::to_string(body.remaining() / 28) + std::string(kLayout));
  mesh.faceRadiosity.resize(faceCount);
  result.faceColour.resize(faceCount);
  mesh.faceStart.reserve(faceCount + 1);
  for (std::size_t f = 0; f < faceCount; ++f) {
    body.need(1, "face", f);
    const std::uint8_t n = body.u8();
    if (n < 3)
      throw InputError(file, 0, "face " + std::to_string(f) + " has " + std::to_string(n) + " vertices; a face needs at least 3");
    body.need(4u * n + 3 + 12, "face", f);
    for (int k = 0; k < n; ++k) {
      const std::uint32_t index = body.u32();
      if (index >= vertexCount)
        throw InputError(file, 0,
                         "face " + std::to_string(f) + " uses vertex " + std::to_string(static_cast<std::int32_t>(index)) +
                             "; the file has " + std::to_string(vertexCount) + " vertices");
      mesh.faceVertices.push_back(index);
    }
    mesh.faceStart.push_back(static_cast<std::uint32_t>(mesh.faceVertices.size()));
    colourAndRadiosity(body, result.faceColour[f], mesh.faceRadiosity[f]);
  }
  if (body.remaining() != 0)
    throw InputError(file, 0, std::to_string(body.remaining()) + " bytes after the last face" + std::string(kLayout));
  return result;
}

}  // namespace radmesh
