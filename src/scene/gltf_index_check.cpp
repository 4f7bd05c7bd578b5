// A glTF 2.0 file's own JSON: the accessor and index data check, KHR_materials_emissive_strength (see gltf_index_check.h).
#include "scene/gltf_index_check.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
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
// No glTF document nests deeper than a few levels (nodes refer to each other by index); extras
// may nest further, but not this far.
constexpr std::size_t kMaxJsonDepth = 1000;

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

// Whether text is RFC 4648 base64, with or without '=' padding (what base64Decoded decodes).
bool isBase64(std::string_view text) {
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  return std::all_of(text.begin(), text.end(), [](char c) { return base64Digit(c) >= 0; });
}

// A data: uri ("data:" media type [";" parameters] "," payload) split as Assimp splits it.
struct DataUri {
  std::string_view mediaType;               // up to the first ';' or ','
  bool base64 = false;                      // the part before the ',' ends with ";base64"
  std::optional<std::string_view> payload;  // after the first ','; none without one
};

// `uri` starts with "data:".
DataUri splitDataUri(std::string_view uri) {
  DataUri d;
  d.mediaType = uri.substr(5, std::min(uri.find_first_of(";,", 5), uri.size()) - 5);
  if (const std::size_t comma = uri.find(','); comma != std::string_view::npos) {
    d.base64 = uri.substr(0, comma).ends_with(";base64");
    d.payload = uri.substr(comma + 1);
  }
  return d;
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

// The JSON text as Assimp's parser (rapidjson, default flags) sees it, for nlohmann to parse the
// same document: up to the first NUL (Assimp parses a NUL-terminated copy), and every byte of an
// ill-formed UTF-8 sequence (RFC 3629 §4) replaced by '?' (rapidjson does not validate the
// encoding, nlohmann refuses it). Such bytes can only stand inside a string: replacing them
// leaves the structure as it was, and a key holding one matches no glTF name either way.
std::string asAssimpSeesIt(std::string_view text) {
  text = text.substr(0, text.find('\0'));
  std::string out(text);
  auto byte = [&](std::size_t i) { return i < out.size() ? static_cast<unsigned char>(out[i]) : 0u; };
  auto in = [](unsigned v, unsigned lo, unsigned hi) { return v >= lo && v <= hi; };
  for (std::size_t i = 0; i < out.size();) {
    const unsigned c = byte(i);
    std::size_t n = 0;  // length of the well-formed sequence at i, 0 if ill-formed
    if (c < 0x80) {
      n = 1;
    } else if (in(c, 0xC2, 0xDF)) {
      n = in(byte(i + 1), 0x80, 0xBF) ? 2 : 0;
    } else if (in(c, 0xE0, 0xEF)) {
      const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
      n = in(byte(i + 1), lo, hi) && in(byte(i + 2), 0x80, 0xBF) ? 3 : 0;
    } else if (in(c, 0xF0, 0xF4)) {
      const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
      n = in(byte(i + 1), lo, hi) && in(byte(i + 2), 0x80, 0xBF) && in(byte(i + 3), 0x80, 0xBF) ? 4 : 0;
    }
    if (n == 0) {
      out[i] = '?';
      n = 1;
    }
    i += n;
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

  // Said as the Assimp reader says Assimp's own parse errors.
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(file, 0, "cannot read it as glTF 2.0: " + message);
  }

  void parse() {
    std::string_view text = bytes;
    if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
      glb = true;
      text = glbJson();
    }
    // As rapidjson keeps it (Assimp looks members up with FindMember): the first of repeated
    // keys, not nlohmann's last. keys[d] holds the keys seen so far in the object open at depth
    // d; an object's start clears its level (its end is not reported inside a skipped value).
    std::vector<std::set<std::string>> keys;
    bool tooDeep = false;
    const json::parser_callback_t firstKeyWins = [&](int depth, json::parse_event_t event, json& parsed) {
      const auto d = static_cast<std::size_t>(depth);
      if (d > kMaxJsonDepth) tooDeep = true;
      if (event == json::parse_event_t::object_start) {
        keys.resize(d + 2);
        keys[d + 1].clear();
      } else if (event == json::parse_event_t::key && d < keys.size()) {
        return keys[d].insert(parsed.get<std::string>()).second;
      }
      return true;
    };
    try {
      doc = json::parse(asAssimpSeesIt(text), firstKeyWins);
    } catch (const json::exception& e) {  // a parse_error, or out_of_range for a number past double
      // nlohmann's what() starts "[json.exception.parse_error.101] "; the rest says where.
      std::string why = e.what();
      if (const auto cut = why.find("] "); cut != std::string::npos) why.erase(0, cut + 2);
      fail(std::string("its ") + (glb ? "JSON chunk" : "JSON") + " cannot be parsed: " + why);
    }
    // rapidjson's default parse recurses and nothing else bounds it (30 000 levels still passed
    // through Assimp 5.2 under ASan here); the bound is a margin, far past any real file.
    if (tooDeep) fail("its JSON nests arrays and objects deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    if (!doc.is_object()) fail("its JSON is not an object, so it is not a glTF 2.0 document");
  }

  // The JSON chunk of a GLB container (glTF 2.0 §4.4), the BIN chunk noted when it follows.
  std::string_view glbJson() {
    if (bytes.size() < 20)
      fail("the .glb container is truncated: " + plural(bytes.size(), "byte", "bytes") +
           ", less than its header and first chunk header");
    const std::uint32_t version = readU32(bytes, 4), length = readU32(bytes, 8);
    if (version != 2) fail("the .glb container has version " + std::to_string(version) + "; radmesh reads glTF 2.0 (version 2)");
    if (length > bytes.size())
      fail("the .glb container is truncated: its header says " + plural(length, "byte", "bytes") + ", the file has " +
           std::to_string(bytes.size()));
    // A header length below the two headers would make every bound below wrap around.
    if (length < 20)
      fail("the .glb container's header says it is " + plural(length, "byte", "bytes") +
           " long, less than its header and first chunk header (20 bytes)");
    const std::size_t end = length;
    const std::uint32_t jsonLength = readU32(bytes, 12);
    if (readU32(bytes, 16) != kChunkJson) fail("the .glb container's first chunk is not its JSON chunk");
    if (jsonLength > end - 20)
      fail("the .glb JSON chunk (" + plural(jsonLength, "byte", "bytes") + ") reaches past the end of the container");
    const std::size_t next = 20 + static_cast<std::size_t>(jsonLength);
    if (end - next >= 8 && readU32(bytes, next + 4) == kChunkBin) {
      const std::uint32_t binLength = readU32(bytes, next);
      if (binLength > end - next - 8)
        fail("the .glb BIN chunk (" + plural(binLength, "byte", "bytes") + ") reaches past the end of the container");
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

// An accessor's layout, checked: where its elements lie and what its sparse part substitutes.
struct AccessorLayout {
  std::optional<std::string_view> view;  // the bytes of its bufferView; none: the base values are zeros
  std::uint64_t offset = 0, stride = 0, count = 0;
  unsigned componentSize = 0, elementSize = 0;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sparse;  // (position, value), SCALAR accessors only
};

// One pass over a document's accessors and index data; holds the buffers it has loaded.
class AccessorChecker {
 public:
  AccessorChecker(const json& doc, std::string_view bytes, std::optional<std::pair<std::size_t, std::size_t>> bin, bool glb,
                  const std::string& file, const BufferLoader& load)
      : doc_(doc), bytes_(bytes), bin_(bin), glb_(glb), file_(file), load_(load) {}

  // The first deferred problem (see Document::checkAccessors), or nullopt.
  std::optional<std::string> run() {
    checkDataUris();
    // The index data first, so a bad index is reported with its mesh and primitive.
    deferring([&] {
      const auto meshes = doc_.find("meshes");
      if (meshes == doc_.end()) return;
      if (!meshes->is_array()) defer("\"meshes\" is not an array");
      for (std::size_t m = 0; m < meshes->size(); ++m) {
        deferring([&] {
          const json& mesh = (*meshes)[m];
          if (!mesh.is_object()) defer("mesh " + std::to_string(m) + " is not an object");
          std::string meshName = "mesh " + std::to_string(m);
          if (const auto name = mesh.find("name");
              name != mesh.end() && name->is_string() && !name->get_ref<const std::string&>().empty())
            meshName += " " + obj::inQuotes(name->get_ref<const std::string&>());
          const auto primitives = mesh.find("primitives");
          if (primitives == mesh.end()) fail(meshName + " has no \"primitives\"");
          if (!primitives->is_array()) defer(meshName + ": \"primitives\" is not an array");
          for (std::size_t p = 0; p < primitives->size(); ++p)
            deferring([&] { checkPrimitive((*primitives)[p], meshName + " primitive " + std::to_string(p)); });
        });
      }
    });
    // Then the layout of every accessor Assimp reads: Assimp 5.2 follows a sparse part's missing
    // bufferView into a null pointer, so it must be checked before Assimp reads the file. One no
    // mesh, skin or animation names is never read, by Assimp either (IncorrectVertexArrays/Cube.gltf
    // of assimp-testmodels has views past its buffer's end that only unused accessors name).
    for (const std::uint64_t a : usedAccessors()) deferring([&] { layout(a, "accessor " + std::to_string(a), false); });
    return deferred_;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_, 0, message); }

  // A problem Assimp reports itself without crashing (a member of the wrong JSON type, a buffer
  // file that is not there): the check skips what it is in and goes on.
  struct Deferred {
    std::string message;
  };
  [[noreturn]] static void defer(const std::string& message) { throw Deferred{message}; }

  template <class Check>
  void deferring(const Check& check) {
    try {
      check();
    } catch (const Deferred& d) {
      if (!deferred_) deferred_ = d.message;
    }
  }

  // Assimp 5.2 decodes a data: uri's base64 into a new[] buffer and leaks it when decoding then
  // throws (found by the fuzzer): on a character that is not base64, and on a long media type
  // (115 characters and more leak). So every data: uri of a buffer or image is checked first:
  // its media type at most 64 printable ASCII characters (glTF's are application/octet-stream,
  // application/gltf-buffer, image/png, image/jpeg), its base64 payload base64 only.
  void checkDataUris() const {
    constexpr std::size_t kMaxMediaType = 64;
    for (const auto& [array, singular] : {std::pair{"buffers", "buffer"}, std::pair{"images", "image"}}) {
      const auto it = doc_.find(array);
      if (it == doc_.end() || !it->is_array()) continue;
      for (std::size_t k = 0; k < it->size(); ++k) {
        const json& entry = (*it)[k];
        if (!entry.is_object()) continue;
        const auto uri = entry.find("uri");
        if (uri == entry.end() || !uri->is_string()) continue;
        const std::string_view u = uri->get_ref<const std::string&>();
        if (!u.starts_with("data:")) continue;
        const DataUri d = splitDataUri(u);
        const std::string_view type = d.mediaType;
        const std::string what = std::string(singular) + " " + std::to_string(k) + "'s data: uri";
        if (type.size() > kMaxMediaType)
          fail(what + " has a media type of " + std::to_string(type.size()) + " characters (at most " +
               std::to_string(kMaxMediaType) +
               "; glTF's are application/octet-stream, application/gltf-buffer, image/png, image/jpeg)");
        for (const char c : type)
          if (c < 0x21 || c > 0x7e) fail(what + " has a media type that is not printable ASCII");
        if (d.base64 && d.payload && !isBase64(*d.payload)) fail(what + " holds a character that is not base64");
      }
    }
  }

  // The accessors mesh primitives (attributes, indices, morph targets), skins
  // (inverseBindMatrices) and animation samplers (input, output) name, in ascending order. A
  // reference that is not a non-negative integer is skipped: a schema error, Assimp's to report.
  std::set<std::uint64_t> usedAccessors() const {
    std::set<std::uint64_t> used;
    auto add = [&used](const json& owner, const char* key) {
      if (const auto it = owner.find(key); it != owner.end() && it->is_number_unsigned()) used.insert(it->get<std::uint64_t>());
    };
    auto addAll = [&used](const json& map) {
      if (!map.is_object()) return;
      for (const auto& [name, v] : map.items())
        if (v.is_number_unsigned()) used.insert(v.get<std::uint64_t>());
    };
    auto array = [this](const char* key) -> const json* {
      const auto it = doc_.find(key);
      return it != doc_.end() && it->is_array() ? &*it : nullptr;
    };
    if (const json* meshes = array("meshes"))
      for (const auto& mesh : *meshes) {
        if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
        for (const auto& p : mesh["primitives"]) {
          if (!p.is_object()) continue;
          add(p, "indices");
          if (p.contains("attributes")) addAll(p["attributes"]);
          if (p.contains("targets") && p["targets"].is_array())
            for (const auto& target : p["targets"]) addAll(target);
        }
      }
    if (const json* skins = array("skins"))
      for (const auto& skin : *skins)
        if (skin.is_object()) add(skin, "inverseBindMatrices");
    if (const json* animations = array("animations"))
      for (const auto& animation : *animations) {
        if (!animation.is_object() || !animation.contains("samplers") || !animation["samplers"].is_array()) continue;
        for (const auto& sampler : animation["samplers"])
          if (sampler.is_object()) {
            add(sampler, "input");
            add(sampler, "output");
          }
      }
    return used;
  }

  // The member `key` of `obj` as a non-negative integer; nullopt when absent.
  std::optional<std::uint64_t> uintMember(const json& obj, const char* key, const std::string& what) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return std::nullopt;
    if (!it->is_number_unsigned()) defer(what + ": \"" + key + "\" is not a non-negative integer");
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
    if (index >= n)
      fail(where + ": " + singular + " " + std::to_string(index) + " does not exist (the file has " + std::to_string(n) + ")");
    const json& e = (*it)[index];
    if (!e.is_object()) defer(where + ": " + singular + " " + std::to_string(index) + " is not an object");
    return e;
  }

  static unsigned componentSize(std::uint64_t componentType) {
    switch (componentType) {
      case 5120:
      case 5121:
        return 1;  // (UNSIGNED_)BYTE
      case 5122:
      case 5123:
        return 2;  // (UNSIGNED_)SHORT
      case 5125:
      case 5126:
        return 4;  // UNSIGNED_INT, FLOAT
      default:
        return 0;
    }
  }

  static bool isIndexType(std::uint64_t componentType) {
    return componentType == 5121 || componentType == 5123 || componentType == 5125;
  }

  // Bytes of one element of `type` with components of `size` bytes; 0 for an unknown type.
  // Matrix columns start on 4-byte boundaries (glTF 2.0 §3.6.2.4): MAT2/MAT3 of 1-byte and MAT3
  // of 2-byte components are padded.
  static unsigned elementSize(const std::string& type, unsigned size) {
    if (type == "SCALAR") return size;
    if (type == "VEC2") return 2 * size;
    if (type == "VEC3") return 3 * size;
    if (type == "VEC4") return 4 * size;
    auto column = [size](unsigned rows) { return (rows * size + 3) / 4 * 4; };
    if (type == "MAT2") return 2 * column(2);
    if (type == "MAT3") return 3 * column(3);
    if (type == "MAT4") return 4 * column(4);
    return 0;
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
      if (!uri->is_string()) defer(where + ": " + what + ": \"uri\" is not a string");
      const std::string& u = uri->get_ref<const std::string&>();
      auto cached = loaded_.find(b);
      if (u.starts_with("data:")) {
        source = "its data: uri";
        if (cached == loaded_.end()) {
          const DataUri d = splitDataUri(u);
          if (!d.payload || !d.base64) fail(where + ": " + what + "'s data: uri is not base64-encoded (\"data:...;base64,...\")");
          // checkDataUris refused a payload with a character that is not base64.
          cached = loaded_.emplace(b, *base64Decoded(*d.payload)).first;
        }
      } else {
        source = "its file " + obj::inQuotes(u);
        if (cached == loaded_.end()) {
          std::optional<std::string> content = load_ ? load_(u) : std::nullopt;
          if (!content)
            defer(where + ": " + what + ": cannot open its file " + obj::inQuotes(u) +
                  " (not beside the glTF file, or unreadable)");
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
      fail(where + ": " + what + " is truncated: " + source + " holds " + plural(data.size(), "byte", "bytes") +
           ", its byteLength says " + std::to_string(byteLength));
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
      fail(where + ": " + what + " (bytes " + std::to_string(offset) + " to " + std::to_string(offset) + " + " +
           std::to_string(length) + ") reaches past the end of buffer " + std::to_string(b) + " (" +
           plural(buffer.size(), "byte", "bytes") + ")");
    return {buffer.substr(offset, length), uintMember(view, "byteStride", where + ": " + what)};
  }

  // Elements [0, count) of `size` bytes, `stride` apart from `offset`: all inside `available`?
  static bool fits(std::uint64_t offset, std::uint64_t stride, std::uint64_t count, unsigned size, std::uint64_t available) {
    if (count == 0) return offset <= available;
    std::uint64_t span = 0;
    if (__builtin_mul_overflow(stride, count - 1, &span) || __builtin_add_overflow(span, size, &span) ||
        __builtin_add_overflow(span, offset, &span))
      return false;
    return span <= available;
  }

  // Assimp 5.2 reads a sparse part's views whatever else is wrong with its accessor (a
  // componentType of the wrong JSON type is left at its default, and it reads on), so a missing
  // or mistyped view is refused here, before anything the check would only defer (found by
  // fuzz_gltf_reader: a sparse "componentType": 5.121 beside values without a "bufferView").
  void requireSparseViews(const json& accessor, const std::string& what) const {
    const auto s = accessor.find("sparse");
    if (s == accessor.end()) return;
    const std::string swhat = what + " sparse";
    if (!s->is_object()) fail(swhat + " is not an object");
    for (const char* part : {"indices", "values"}) {
      const auto p = s->find(part);
      if (p == s->end() || !p->is_object()) fail(swhat + " has no \"" + part + "\" object");
      const auto view = p->find("bufferView");
      if (view == p->end()) fail(swhat + " " + part + " has no \"bufferView\"");
      if (!view->is_number_unsigned()) fail(swhat + " " + part + ": \"bufferView\" is not a non-negative integer");
      element("bufferViews", "bufferView", view->get<std::uint64_t>(), swhat + " " + part);
    }
  }

  // Accessor a's layout, every range checked; `what` names it in messages. The sparse values are
  // read (as unsigned scalars) only when `readSparseValues`, for an index accessor.
  AccessorLayout layout(std::uint64_t a, const std::string& what, bool readSparseValues) {
    const json& accessor = element("accessors", "accessor", a, what);
    requireSparseViews(accessor, what);
    AccessorLayout l;
    const std::uint64_t componentType = requiredUint(accessor, "componentType", what);
    l.componentSize = componentSize(componentType);
    if (l.componentSize == 0)
      fail(what + " has componentType " + std::to_string(componentType) + ", none of glTF's (5120-5123, 5125, 5126)");
    const auto type = accessor.find("type");
    if (type == accessor.end()) fail(what + " has no \"type\"");
    if (!type->is_string()) defer(what + ": \"type\" is not a string");
    l.elementSize = elementSize(type->get_ref<const std::string&>(), l.componentSize);
    if (l.elementSize == 0)
      fail(what + " has type " + obj::inQuotes(type->get_ref<const std::string&>()) +
           ", none of glTF's (SCALAR, VEC2-4, MAT2-4)");
    l.count = requiredUint(accessor, "count", what);
    l.offset = uintMember(accessor, "byteOffset", what).value_or(0);
    if (const auto bv = uintMember(accessor, "bufferView", what)) {
      const View view = viewBytes(*bv, what);
      l.view = view.bytes;
      l.stride = view.byteStride.value_or(l.elementSize);
      if (l.stride < l.elementSize)
        fail(what + ": its bufferView's byteStride " + std::to_string(l.stride) + " is less than an element's " +
             plural(l.elementSize, "byte", "bytes"));
      if (!fits(l.offset, l.stride, l.count, l.elementSize, view.bytes.size()))
        fail(what + " (" + plural(l.count, "element", "elements") + " of " + plural(l.elementSize, "byte", "bytes") + ", " +
             std::to_string(l.stride) + " apart, from byte " + std::to_string(l.offset) +
             ") reaches past the end of bufferView " + std::to_string(*bv) + " (" + plural(view.bytes.size(), "byte", "bytes") +
             ")");
    }
    // Sparse substitutions (glTF 2.0 §3.6.2.3): values replacing the base at given positions.
    if (const auto s = accessor.find("sparse"); s != accessor.end()) {
      // requireSparseViews has checked the part and its two views' presence and type.
      const std::string swhat = what + " sparse";
      const std::uint64_t n = requiredUint(*s, "count", swhat);
      const auto si = s->find("indices"), sv = s->find("values");
      const std::uint64_t indexType = requiredUint(*si, "componentType", swhat + " indices");
      if (!isIndexType(indexType))
        fail(swhat + " indices have componentType " + std::to_string(indexType) + "; they are 5121, 5123 or 5125");
      const unsigned indexSize = componentSize(indexType);
      const View iv = viewBytes(requiredUint(*si, "bufferView", swhat + " indices"), swhat + " indices");
      const View vv = viewBytes(requiredUint(*sv, "bufferView", swhat + " values"), swhat + " values");
      const std::uint64_t io = uintMember(*si, "byteOffset", swhat + " indices").value_or(0);
      const std::uint64_t vo = uintMember(*sv, "byteOffset", swhat + " values").value_or(0);
      if (!fits(io, indexSize, n, indexSize, iv.bytes.size()))
        fail(swhat + " indices (" + plural(n, "index", "indices") + ") reach past the end of their bufferView");
      if (!fits(vo, l.elementSize, n, l.elementSize, vv.bytes.size()))
        fail(swhat + " values (" + plural(n, "value", "values") + ") reach past the end of their bufferView");
      if (readSparseValues) l.sparse.reserve(n);  // n <= the bytes of its views, checked above
      for (std::uint64_t k = 0; k < n; ++k) {
        const std::uint32_t target = readComponent(iv.bytes, io + k * indexSize, indexSize);
        if (target >= l.count)
          fail(swhat + ": substitution " + std::to_string(k) + " targets position " + std::to_string(target) +
               ", out of range: the accessor has " + plural(l.count, "element", "elements"));
        if (readSparseValues) l.sparse.emplace_back(target, readComponent(vv.bytes, vo + k * l.elementSize, l.componentSize));
      }
    }
    return l;
  }

  // The primitive's mode and enough vertices for it: Assimp 5.2 makes count - 2 faces of a
  // triangle strip or fan and count - 1 of a line strip, so a count below that wraps around to a
  // 64 GB allocation (found by fuzz_gltf_reader).
  void checkMode(const json& primitive, const std::string& where) {
    const std::uint64_t mode = uintMember(primitive, "mode", where).value_or(4);
    if (mode > 6)
      fail(where + " has mode " + std::to_string(mode) +
           ", none of glTF's (0-6: points, lines, line loop, line strip, triangles, strip, fan)");
    std::uint64_t vertices = 0;  // what Assimp counts: the indices, else the positions
    const auto indices = primitive.find("indices");
    const auto attributes = primitive.find("attributes");
    if (indices != primitive.end()) {
      vertices = requiredUint(element("accessors", "accessor", requiredUint(primitive, "indices", where), where), "count",
                              where + ": indices accessor");
    } else if (attributes != primitive.end() && attributes->is_object() && attributes->contains("POSITION")) {
      vertices =
          requiredUint(element("accessors", "accessor", requiredUint(*attributes, "POSITION", where + ": attributes"), where),
                       "count", where + ": POSITION accessor");
    }
    const std::uint64_t least = mode == 5 || mode == 6 ? 3 : mode == 2 || mode == 3 ? 2 : 0;
    if (vertices < least)
      fail(where + ": a " +
           (mode == 5   ? "triangle strip"
            : mode == 6 ? "triangle fan"
            : mode == 2 ? "line loop"
                        : "line strip") +
           " needs " + std::to_string(least) + " vertices at least; it has " + std::to_string(vertices));
  }

  void checkPrimitive(const json& primitive, const std::string& where) {
    if (!primitive.is_object()) defer(where + " is not an object");
    if (const auto ext = primitive.find("extensions");
        ext != primitive.end() && ext->is_object() && ext->contains("KHR_draco_mesh_compression"))
      return;
    checkMode(primitive, where);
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
    if (!isIndexType(componentType))
      fail(what + " has componentType " + std::to_string(componentType) +
           "; indices are 5121, 5123 or 5125 (unsigned byte, short, int)");
    const AccessorLayout l = layout(a, what, true);
    if (l.count > 0 && vertices == 0)
      fail(where + ": it has " + plural(l.count, "index", "indices") + " but no vertex (its POSITION accessor's count is 0)");

    // The first out-of-range index, by position in the accessor.
    std::optional<std::pair<std::uint64_t, std::uint64_t>> bad;  // position, value
    auto note = [&](std::uint64_t position, std::uint64_t value) {
      if (value >= vertices && (!bad || position < bad->first)) bad = {position, value};
    };
    if (l.view) {
      // count <= the view's length here (each index takes a byte at least), so this is bounded.
      std::vector<bool> replaced(l.sparse.empty() ? 0 : l.count, false);
      for (const auto& [target, value] : l.sparse) replaced[target] = true;
      for (std::uint64_t i = 0; i < l.count && !bad; ++i)  // positions ascend: the first found is the first
        if (replaced.empty() || !replaced[i]) note(i, readComponent(*l.view, l.offset + i * l.stride, l.componentSize));
    }
    // Without a bufferView the base values are zeros (glTF 2.0 §3.6.2.3), in range: vertices >= 1.
    for (const auto& [target, value] : l.sparse) note(target, value);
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
  std::optional<std::string> deferred_;
};

}  // namespace

std::optional<std::string> Document::checkAccessors(const BufferLoader& load) const {
  return AccessorChecker(impl_->doc, impl_->bytes, impl_->bin, impl_->glb, impl_->file, load).run();
}

}  // namespace radmesh::gltf
