// A glTF 2.0 file's own JSON: the index data check and KHR_materials_emissive_strength (see gltf_index_check.h).
#include "scene/gltf_index_check.h"

#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/obj_lexer.h"

namespace radmesh::gltf {

using nlohmann::json;

namespace {

constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON", little-endian
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

std::uint32_t readU32(std::string_view bytes, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3])) << 24;
}

// One little-endian unsigned component of `size` bytes (1, 2 or 4).
std::uint32_t readComponent(std::string_view bytes, std::uint64_t at, unsigned size) {
  std::uint32_t v = 0;
  for (unsigned k = 0; k < size; ++k) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
  return v;
}

int base64Digit(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// RFC 4648 base64 with or without '=' padding; nullopt for any other character.
std::optional<std::string> base64Decoded(std::string_view text) {
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  std::string out;
  out.reserve(text.size() / 4 * 3 + 2);
  std::uint32_t bits = 0;
  int held = 0;
  for (char c : text) {
    const int d = base64Digit(c);
    if (d < 0) return std::nullopt;
    bits = bits << 6 | static_cast<std::uint32_t>(d);
    held += 6;
    if (held >= 8) {
      held -= 8;
      out += static_cast<char>(bits >> held & 0xFF);
    }
  }
  return out;
}

std::string plural(std::uint64_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

}  // namespace

struct Document::Impl {
  std::string bytes;
  std::string file;
  json doc;
  bool glb = false;
  std::optional<std::pair<std::size_t, std::size_t>> bin;  // offset and length of the BIN chunk

  [[noreturn]] void fail(const std::string& message) const { throw InputError(file, 0, message); }

  void parse() {
    std::string_view text = bytes;
    if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
      glb = true;
      text = glbJson();
    }
    try {
      doc = json::parse(text);
    } catch (const json::parse_error& e) {
      // nlohmann's what() starts "[json.exception.parse_error.101] "; the rest says where.
      std::string why = e.what();
      if (const auto cut = why.find("] "); cut != std::string::npos) why.erase(0, cut + 2);
      fail(std::string("its ") + (glb ? "JSON chunk" : "JSON") + " cannot be parsed: " + why);
    }
    if (!doc.is_object()) fail("its JSON is not an object, so it is not a glTF 2.0 document");
  }

  // The JSON chunk of a GLB container (glTF 2.0 §4.4), the BIN chunk noted when it follows.
  std::string_view glbJson() {
    if (bytes.size() < 20) fail("the .glb container is truncated: " + plural(bytes.size(), "byte", "bytes") + ", less than its header and first chunk header");
    const std::uint32_t version = readU32(bytes, 4), length = readU32(bytes, 8);
    if (version != 2) fail("the .glb container has version " + std::to_string(version) + "; radmesh reads glTF 2.0 (version 2)");
    if (length > bytes.size())
      fail("the .glb container is truncated: its header says " + plural(length, "byte", "bytes") + ", the file has " + std::to_string(bytes.size()));
    const std::size_t end = length;
    const std::uint32_t jsonLength = readU32(bytes, 12);
    if (readU32(bytes, 16) != kChunkJson) fail("the .glb container's first chunk is not its JSON chunk");
    if (jsonLength > end - 20) fail("the .glb JSON chunk (" + plural(jsonLength, "byte", "bytes") + ") reaches past the end of the container");
    const std::size_t next = 20 + static_cast<std::size_t>(jsonLength);
    if (end - next >= 8 && readU32(bytes, next + 4) == kChunkBin) {
      const std::uint32_t binLength = readU32(bytes, next);
      if (binLength > end - next - 8) fail("the .glb BIN chunk (" + plural(binLength, "byte", "bytes") + ") reaches past the end of the container");
      bin = std::make_pair(next + 8, static_cast<std::size_t>(binLength));
    }
    return std::string_view(bytes).substr(20, jsonLength);
  }
};

Document::Document(std::string bytes, std::string file) : impl_(std::make_unique<Impl>()) {
  impl_->bytes = std::move(bytes);
  impl_->file = std::move(file);
  impl_->parse();
}

Document::~Document() = default;
Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;

std::vector<double> Document::emissiveStrengths() const {
  const json& doc = impl_->doc;
  std::vector<double> strengths;
  const auto materials = doc.find("materials");
  if (materials == doc.end() || !materials->is_array()) return strengths;
  for (const auto& m : *materials) {
    double strength = 1;
    if (m.is_object() && m.contains("extensions") && m["extensions"].is_object()) {
      const auto& ext = m["extensions"];
      if (ext.contains("KHR_materials_emissive_strength") && ext["KHR_materials_emissive_strength"].is_object()) {
        const auto& e = ext["KHR_materials_emissive_strength"];
        if (e.contains("emissiveStrength") && e["emissiveStrength"].is_number()) strength = e["emissiveStrength"].get<double>();
      }
    }
    strengths.push_back(strength);
  }
  return strengths;
}

namespace {

// One pass over a document's index data; holds the buffers it has loaded.
class IndexChecker {
 public:
  IndexChecker(const json& doc, std::string_view bytes, std::optional<std::pair<std::size_t, std::size_t>> bin, bool glb,
               const std::string& file, const BufferLoader& load)
      : doc_(doc), bytes_(bytes), bin_(bin), glb_(glb), file_(file), load_(load) {}

  void run() {
    const auto meshes = doc_.find("meshes");
    if (meshes == doc_.end()) return;
    if (!meshes->is_array()) fail("\"meshes\" is not an array");
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      const json& mesh = (*meshes)[m];
      if (!mesh.is_object()) fail("mesh " + std::to_string(m) + " is not an object");
      std::string meshName = "mesh " + std::to_string(m);
      if (const auto name = mesh.find("name"); name != mesh.end() && name->is_string() && !name->get_ref<const std::string&>().empty())
        meshName += " " + obj::inQuotes(name->get_ref<const std::string&>());
      const auto primitives = mesh.find("primitives");
      if (primitives == mesh.end() || !primitives->is_array()) fail(meshName + " has no \"primitives\" array");
      for (std::size_t p = 0; p < primitives->size(); ++p) checkPrimitive((*primitives)[p], meshName + " primitive " + std::to_string(p));
    }
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_, 0, message); }

  // The member `key` of `obj` as a non-negative integer; nullopt when absent.
  std::optional<std::uint64_t> uintMember(const json& obj, const char* key, const std::string& what) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return std::nullopt;
    if (!it->is_number_unsigned()) fail(what + ": \"" + key + "\" is not a non-negative integer");
    return it->get<std::uint64_t>();
  }

  std::uint64_t requiredUint(const json& obj, const char* key, const std::string& what) const {
    const std::optional<std::uint64_t> v = uintMember(obj, key, what);
    if (!v) fail(what + " has no \"" + key + "\"");
    return *v;
  }

  // Element `index` of the top-level array `array` ("accessors", "bufferViews", "buffers").
  const json& element(const char* array, const char* singular, std::uint64_t index, const std::string& where) const {
    const auto it = doc_.find(array);
    const std::size_t n = it != doc_.end() && it->is_array() ? it->size() : 0;
    if (index >= n) fail(where + ": " + singular + " " + std::to_string(index) + " does not exist (the file has " + std::to_string(n) + ")");
    const json& e = (*it)[index];
    if (!e.is_object()) fail(where + ": " + singular + " " + std::to_string(index) + " is not an object");
    return e;
  }

  static unsigned componentSize(std::uint64_t componentType) {
    switch (componentType) {
      case 5121: return 1;  // UNSIGNED_BYTE
      case 5123: return 2;  // UNSIGNED_SHORT
      case 5125: return 4;  // UNSIGNED_INT
      default: return 0;
    }
  }

  // The first byteLength bytes of buffer b, which must all be there.
  std::string_view bufferBytes(std::uint64_t b, const std::string& where) {
    const std::string what = "buffer " + std::to_string(b);
    const json& buffer = element("buffers", "buffer", b, where);
    const std::uint64_t byteLength = requiredUint(buffer, "byteLength", where + ": " + what);
    std::string_view data;
    std::string source;
    const auto uri = buffer.find("uri");
    if (uri != buffer.end()) {
      if (!uri->is_string()) fail(where + ": " + what + ": \"uri\" is not a string");
      const std::string& u = uri->get_ref<const std::string&>();
      auto cached = loaded_.find(b);
      if (u.starts_with("data:")) {
        source = "its data: uri";
        if (cached == loaded_.end()) {
          const std::size_t comma = u.find(',');
          if (comma == std::string::npos || !std::string_view(u).substr(0, comma).ends_with(";base64"))
            fail(where + ": " + what + "'s data: uri is not base64-encoded (\"data:...;base64,...\")");
          std::optional<std::string> decoded = base64Decoded(std::string_view(u).substr(comma + 1));
          if (!decoded) fail(where + ": " + what + "'s data: uri holds a character that is not base64");
          cached = loaded_.emplace(b, std::move(*decoded)).first;
        }
      } else {
        source = "its file " + obj::inQuotes(u);
        if (cached == loaded_.end()) {
          std::optional<std::string> content = load_ ? load_(u) : std::nullopt;
          if (!content) fail(where + ": " + what + ": cannot read its file " + obj::inQuotes(u));
          cached = loaded_.emplace(b, std::move(*content)).first;
        }
      }
      data = cached->second;
    } else if (glb_ && b == 0 && bin_) {
      source = "the .glb BIN chunk";
      data = bytes_.substr(bin_->first, bin_->second);
    } else {
      fail(where + ": " + what + " has no \"uri\"" + (glb_ ? " and is not the .glb BIN chunk" : ""));
    }
    if (data.size() < byteLength)
      fail(where + ": " + what + " is truncated: " + source + " holds " + plural(data.size(), "byte", "bytes") + ", its byteLength says " +
           std::to_string(byteLength));
    return data.substr(0, byteLength);
  }

  struct View {
    std::string_view bytes;
    std::optional<std::uint64_t> byteStride;
  };

  View viewBytes(std::uint64_t v, const std::string& where) {
    const std::string what = "bufferView " + std::to_string(v);
    const json& view = element("bufferViews", "bufferView", v, where);
    const std::uint64_t b = requiredUint(view, "buffer", where + ": " + what);
    const std::uint64_t offset = uintMember(view, "byteOffset", where + ": " + what).value_or(0);
    const std::uint64_t length = requiredUint(view, "byteLength", where + ": " + what);
    const std::string_view buffer = bufferBytes(b, where);
    if (offset > buffer.size() || length > buffer.size() - offset)
      fail(where + ": " + what + " (bytes " + std::to_string(offset) + " to " + std::to_string(offset) + " + " + std::to_string(length) +
           ") reaches past the end of buffer " + std::to_string(b) + " (" + plural(buffer.size(), "byte", "bytes") + ")");
    return {buffer.substr(offset, length), uintMember(view, "byteStride", where + ": " + what)};
  }

  // Elements [0, count) of `size` bytes, `stride` apart from `offset` in `bytes`: all inside?
  static bool fits(std::uint64_t offset, std::uint64_t stride, std::uint64_t count, unsigned size, std::uint64_t available) {
    if (count == 0) return offset <= available;
    std::uint64_t span = 0;
    if (__builtin_mul_overflow(stride, count - 1, &span) || __builtin_add_overflow(span, size, &span) ||
        __builtin_add_overflow(span, offset, &span))
      return false;
    return span <= available;
  }

  void checkPrimitive(const json& primitive, const std::string& where) {
    if (!primitive.is_object()) fail(where + " is not an object");
    if (const auto ext = primitive.find("extensions"); ext != primitive.end() && ext->is_object() && ext->contains("KHR_draco_mesh_compression"))
      return;
    const auto indices = primitive.find("indices");
    if (indices == primitive.end()) return;
    const auto attributes = primitive.find("attributes");
    if (attributes == primitive.end() || !attributes->is_object() || !attributes->contains("POSITION")) return;
    const std::uint64_t positionAccessor = requiredUint(*attributes, "POSITION", where + ": attributes");
    const std::uint64_t vertices = requiredUint(element("accessors", "accessor", positionAccessor, where), "count",
                                                where + ": POSITION accessor " + std::to_string(positionAccessor));
    const std::uint64_t a = requiredUint(primitive, "indices", where);
    const std::string what = where + ": indices accessor " + std::to_string(a);
    const json& accessor = element("accessors", "accessor", a, where);

    const auto type = accessor.find("type");
    if (type == accessor.end() || !type->is_string() || type->get_ref<const std::string&>() != "SCALAR")
      fail(what + " is not of type \"SCALAR\"; indices are single numbers");
    const std::uint64_t componentType = requiredUint(accessor, "componentType", what);
    const unsigned size = componentSize(componentType);
    if (size == 0)
      fail(what + " has componentType " + std::to_string(componentType) +
           "; indices are 5121, 5123 or 5125 (unsigned byte, short, int)");
    const std::uint64_t count = requiredUint(accessor, "count", what);
    if (count > 0 && vertices == 0)
      fail(where + ": it has " + plural(count, "index", "indices") + " but no vertex (its POSITION accessor's count is 0)");
    const std::uint64_t offset = uintMember(accessor, "byteOffset", what).value_or(0);

    // The first out-of-range index, by position in the accessor.
    std::optional<std::pair<std::uint64_t, std::uint64_t>> bad;  // position, value
    auto note = [&](std::uint64_t position, std::uint64_t value) {
      if (value >= vertices && (!bad || position < bad->first)) bad = {position, value};
    };

    // Sparse substitutions (glTF 2.0 §3.6.2.3): values replacing the base at sorted indices.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> sparse;
    if (const auto s = accessor.find("sparse"); s != accessor.end()) {
      const std::string swhat = what + " sparse";
      if (!s->is_object()) fail(swhat + " is not an object");
      const std::uint64_t n = requiredUint(*s, "count", swhat);
      const auto si = s->find("indices"), sv = s->find("values");
      if (si == s->end() || !si->is_object() || sv == s->end() || !sv->is_object()) fail(swhat + " has no \"indices\" or \"values\" object");
      const unsigned indexSize = componentSize(requiredUint(*si, "componentType", swhat + " indices"));
      if (indexSize == 0) fail(swhat + " indices have a componentType other than 5121, 5123 or 5125");
      const View iv = viewBytes(requiredUint(*si, "bufferView", swhat + " indices"), swhat + " indices");
      const View vv = viewBytes(requiredUint(*sv, "bufferView", swhat + " values"), swhat + " values");
      const std::uint64_t io = uintMember(*si, "byteOffset", swhat + " indices").value_or(0);
      const std::uint64_t vo = uintMember(*sv, "byteOffset", swhat + " values").value_or(0);
      if (!fits(io, indexSize, n, indexSize, iv.bytes.size()))
        fail(swhat + " indices (" + plural(n, "index", "indices") + ") reach past the end of their bufferView");
      if (!fits(vo, size, n, size, vv.bytes.size()))
        fail(swhat + " values (" + plural(n, "value", "values") + ") reach past the end of their bufferView");
      sparse.reserve(n);
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::uint32_t target = readComponent(iv.bytes, io + k * indexSize, indexSize);
        if (target >= count)
          fail(swhat + ": substitution " + std::to_string(k) + " targets position " + std::to_string(target) +
               ", out of range: the accessor has " + plural(count, "element", "elements"));
        sparse.emplace_back(target, readComponent(vv.bytes, vo + k * size, size));
      }
    }

    if (const auto bv = uintMember(accessor, "bufferView", what)) {
      const View view = viewBytes(*bv, what);
      const std::uint64_t stride = view.byteStride.value_or(size);
      if (stride < size) fail(what + ": its bufferView's byteStride " + std::to_string(stride) + " is less than an index's " + std::to_string(size) + " bytes");
      if (!fits(offset, stride, count, size, view.bytes.size()))
        fail(what + " (" + plural(count, "index", "indices") + " of " + plural(size, "byte", "bytes") + ", " + std::to_string(stride) +
             " apart, from byte " + std::to_string(offset) + ") reaches past the end of bufferView " + std::to_string(*bv) + " (" +
             plural(view.bytes.size(), "byte", "bytes") + ")");
      // count <= the view's length here (each index takes a byte at least), so this is bounded.
      std::vector<bool> replaced(sparse.empty() ? 0 : count, false);
      for (const auto& [target, value] : sparse) replaced[target] = true;
      for (std::uint64_t i = 0; i < count; ++i) {
        if (!replaced.empty() && replaced[i]) continue;
        note(i, readComponent(view.bytes, offset + i * stride, size));
        if (bad) break;  // positions ascend: the first one found is the first one
      }
    }
    // Without a bufferView the base values are zeros (glTF 2.0 §3.6.2.3), in range: vertices >= 1.
    for (const auto& [target, value] : sparse) note(target, value);
    if (bad)
      fail(where + ": index " + std::to_string(bad->second) + " at position " + std::to_string(bad->first) +
           " is out of range (the primitive has " + plural(vertices, "vertex", "vertices") + ")");
  }

  const json& doc_;
  std::string_view bytes_;
  std::optional<std::pair<std::size_t, std::size_t>> bin_;
  bool glb_;
  const std::string& file_;
  const BufferLoader& load_;
  std::map<std::uint64_t, std::string> loaded_;  // buffer index -> its bytes (file or data: uri)
};

}  // namespace

void Document::checkIndices(const BufferLoader& load) const {
  IndexChecker(impl_->doc, impl_->bytes, impl_->bin, impl_->glb, impl_->file, load).run();
}

}  // namespace radmesh::gltf
