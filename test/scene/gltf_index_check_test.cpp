// Tests for the glTF index data check on tiny hand-made .gltf/.glb files (in memory, and in a temp dir through readScene).
#include "scene/gltf_index_check.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/scene_reader.h"

namespace radmesh::gltf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    auto byte = [&](std::size_t k) {
      return k < bytes.size() ? static_cast<unsigned>(static_cast<unsigned char>(bytes[k])) : 0u;
    };
    const unsigned v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

template <class T>
std::string bytesOf(const std::vector<T>& values) {
  std::string out(values.size() * sizeof(T), '\0');
  std::memcpy(out.data(), values.data(), out.size());  // x86/ARM little-endian, as glTF is
  return out;
}

/// A unit square of 4 vertices (float positions, bytes 0..47 of buffer 0) whose indices
/// (componentType `componentType`, packed, from byte 48) are `indices`; the buffer is
/// `uri` (or the .glb BIN chunk when uri is empty). `buffer` receives the buffer's bytes.
json square(const std::string& indexBytes, int componentType, std::size_t count, const std::string& uri, std::string& buffer) {
  buffer = bytesOf(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}) + indexBytes;
  buffer.resize((buffer.size() + 3) / 4 * 4, '\0');
  json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({{{"mesh", 0}}})},
      {"meshes",
       json::array({{{"name", "quad"}, {"primitives", json::array({{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}})}}})},
      {"accessors",
       json::array(
           {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
            {{"bufferView", 1}, {"componentType", componentType}, {"count", count}, {"type", "SCALAR"}}})},
      {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                                   {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", indexBytes.size()}}})},
      {"buffers", json::array({{{"byteLength", buffer.size()}}})},
  };
  if (!uri.empty()) doc["buffers"][0]["uri"] = uri;
  return doc;
}

json squareU16(const std::vector<std::uint16_t>& indices, const std::string& uri, std::string& buffer) {
  return square(bytesOf(indices), 5123, indices.size(), uri, buffer);
}

std::string dataUri(const std::string& bytes) { return "data:application/octet-stream;base64," + base64(bytes); }

/// A GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded) when bin is given.
std::string glb(const json& doc, const std::string* bin) {
  std::string text = doc.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  auto u32 = [](std::uint32_t v) { return bytesOf(std::vector<std::uint32_t>{v}); };
  std::string chunks = u32(static_cast<std::uint32_t>(text.size())) + "JSON" + text;
  if (bin) {
    std::string padded = *bin;
    padded.resize((padded.size() + 3) / 4 * 4, '\0');
    chunks += u32(static_cast<std::uint32_t>(padded.size())) + std::string("BIN\0", 4) + padded;
  }
  return "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + chunks.size())) + chunks;
}

/// Serves external buffers from memory.
struct Files {
  std::map<std::string, std::string> byUri;
  int loads = 0;
  BufferLoader loader() {
    return [this](const std::string& uri) -> std::optional<std::string> {
      ++loads;
      const auto it = byUri.find(uri);
      if (it == byUri.end()) return std::nullopt;
      return it->second;
    };
  }
};

/// checkAccessors' message, "deferred: " and the problem it returns rather than throws, or ""
/// when it accepts the document.
std::string problem(const std::string& bytes, Files& files, const std::string& name = "t.gltf") {
  try {
    if (const std::optional<std::string> deferred = Document(bytes, name).checkAccessors(files.loader()))
      return "deferred: " + *deferred;
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string problem(const json& doc, Files& files) { return problem(doc.dump(), files); }

TEST(GltfIndexCheck, AcceptsIndicesInRangeFromAnExternalBin) {
  std::string bin;
  const json doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  EXPECT_EQ(problem(doc, files), "");
  EXPECT_EQ(files.loads, 1);  // one buffer, loaded once for both accessors
}

TEST(GltfIndexCheck, RefusesAnIndexOutOfRangeInABinNamingMeshPrimitivePositionAndValue) {
  std::string bin;
  const json doc = squareU16({0, 1, 2, 0, 2, 4}, "t.bin", bin);  // 4 of 4 vertices: one past the end
  Files files{{{"t.bin", bin}}};
  EXPECT_EQ(problem(doc, files),
            "t.gltf: mesh 0 'quad' primitive 0: index 4 at position 5 is out of range (the primitive has 4 vertices)");
}

TEST(GltfIndexCheck, ReportsTheFirstBadIndexByPosition) {
  std::string bin;
  const json doc = squareU16({0, 1, 7, 0, 9, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  EXPECT_NE(problem(doc, files).find("index 7 at position 2 is out of range"), std::string::npos);
}

TEST(GltfIndexCheck, ReadsUnsignedByteIndicesFromADataUri) {
  std::string buffer;
  json doc = square(std::string{0, 1, 2, 0, 2, 3}, 5121, 6, "", buffer);
  doc["buffers"][0]["uri"] = dataUri(buffer);
  Files files;
  EXPECT_EQ(problem(doc, files), "");
  EXPECT_EQ(files.loads, 0);  // a data: uri loads no file

  doc = square(std::string{0, 1, 2, 0, 2, static_cast<char>(200)}, 5121, 6, "", buffer);
  doc["buffers"][0]["uri"] = dataUri(buffer);
  EXPECT_EQ(problem(doc, files),
            "t.gltf: mesh 0 'quad' primitive 0: index 200 at position 5 is out of range (the primitive has 4 vertices)");
}

// Assimp 5.2 leaks a data: uri's decoded bytes when decoding throws: on a long media type (the
// glTF fuzzer found it with 124 characters; from 115 on it leaks) and on a character that is
// not base64 (found next). Such uris are refused first, in every buffer and image.
TEST(GltfIndexCheck, RefusesADataUriWithALongOrNonAsciiMediaTypeOrNonBase64Data) {
  std::string buffer;
  json doc = square(std::string{0, 1, 2, 0, 2, 3}, 5121, 6, "", buffer);
  Files files;
  const std::string payload = ";base64," + base64(buffer);
  doc["buffers"][0]["uri"] = "data:" + std::string(64, 'a') + payload;  // 64: the longest accepted
  EXPECT_EQ(problem(doc, files), "");
  doc["buffers"][0]["uri"] = "data:" + std::string(115, 'a') + payload;
  EXPECT_EQ(problem(doc, files),
            "t.gltf: buffer 0's data: uri has a media type of 115 characters (at most 64; glTF's are "
            "application/octet-stream, application/gltf-buffer, image/png, image/jpeg)");
  doc["buffers"][0]["uri"] = "data:application/octet stream" + payload;
  EXPECT_EQ(problem(doc, files), "t.gltf: buffer 0's data: uri has a media type that is not printable ASCII");
  // The fuzzer's input: bytes that are not UTF-8 inside the media type. The JSON is read as
  // Assimp reads it (each such byte one '?'), so the length is what refuses it.
  doc["buffers"][0]["uri"] = "data:application/octet-streaQQm" + payload;
  std::string text = doc.dump();
  text.replace(text.find("QQ"), 2, std::string(100, '\xff'));
  EXPECT_EQ(problem(text, files),
            "t.gltf: buffer 0's data: uri has a media type of 124 characters (at most 64; glTF's are "
            "application/octet-stream, application/gltf-buffer, image/png, image/jpeg)");
  // The second input: a '-' in the payload of a buffer that no index accessor reads.
  doc["buffers"][0]["uri"] = dataUri(buffer);
  doc["buffers"].push_back({{"byteLength", 3}, {"uri", "data:application/octet-stream;base64,AA-A"}});
  EXPECT_EQ(problem(doc, files), "t.gltf: buffer 1's data: uri holds a character that is not base64");
  doc["buffers"].erase(1);
  doc["images"] = json::array({{{"uri", "data:image/png;base64,AA\"A"}}});
  EXPECT_EQ(problem(doc, files), "t.gltf: image 0's data: uri holds a character that is not base64");
  doc["images"] = json::array({{{"uri", "data:" + std::string(100, 'x') + ";base64,AAAA"}}});
  EXPECT_EQ(problem(doc, files),
            "t.gltf: image 0's data: uri has a media type of 100 characters (at most 64; glTF's are "
            "application/octet-stream, application/gltf-buffer, image/png, image/jpeg)");
}

TEST(GltfIndexCheck, ReadsUnsignedIntIndicesFromTheGlbBinChunk) {
  std::string bin;
  json doc = square(bytesOf(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}), 5125, 6, "", bin);
  Files files;
  EXPECT_EQ(problem(glb(doc, &bin), files, "t.glb"), "");

  // 65536 does not fit 16 bits: it is read as a whole 32-bit value, not truncated to 0.
  doc = square(bytesOf(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 65536}), 5125, 6, "", bin);
  EXPECT_EQ(problem(glb(doc, &bin), files, "t.glb"),
            "t.glb: mesh 0 'quad' primitive 0: index 65536 at position 5 is out of range (the primitive has 4 vertices)");
  // A .glb buffer 0 without uri and no BIN chunk has no bytes.
  EXPECT_NE(problem(glb(doc, nullptr), files, "t.glb").find("buffer 0 has no \"uri\" and is not the .glb BIN chunk"),
            std::string::npos);
}

TEST(GltfIndexCheck, RefusesATruncatedBinRatherThanReadingPastIt) {
  std::string bin;
  const json doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);  // 60 bytes
  Files files{{{"t.bin", bin.substr(0, 50)}}};
  EXPECT_EQ(problem(doc, files),
            "t.gltf: mesh 0 'quad' primitive 0: indices accessor 1: buffer 0 is truncated: its file 't.bin' holds 50 bytes, its "
            "byteLength says 60");
}

// Assimp names a missing .bin itself ("could not open referenced file"), and a member of the
// wrong type: those are returned for the caller to raise if Assimp reads the file anyway.
TEST(GltfIndexCheck, DefersAMissingBinAndAWrongTypeButChecksTheRest) {
  std::string bin;
  json doc = squareU16({0, 1, 2}, "gone.bin", bin);
  Files files;
  EXPECT_EQ(problem(doc, files),
            "deferred: mesh 0 'quad' primitive 0: indices accessor 1: buffer 0: cannot open its file 'gone.bin' (not beside the "
            "glTF file, or unreadable)");

  doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  files.byUri["t.bin"] = bin;
  doc["meshes"].push_back({{"primitives", "not an array"}});
  EXPECT_EQ(problem(doc, files), "deferred: mesh 1: \"primitives\" is not an array");
  // The deferred problem does not hide a real one elsewhere: mesh 0's bad index is still found.
  doc = squareU16({0, 1, 2, 0, 2, 7}, "t.bin", bin);
  files.byUri["t.bin"] = bin;
  doc["meshes"].insert(doc["meshes"].begin(), json{{"primitives", "not an array"}});
  doc["scenes"][0]["nodes"] = {0};
  EXPECT_NE(problem(doc, files).find("mesh 1 'quad' primitive 0: index 7 at position 5 is out of range"), std::string::npos);
}

TEST(GltfIndexCheck, RefusesABufferViewOrAccessorReachingPastItsContainer) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  doc["bufferViews"][1]["byteLength"] = 13;  // 48 + 13 > 60
  EXPECT_NE(problem(doc, files).find("bufferView 1 (bytes 48 to 48 + 13) reaches past the end of buffer 0 (60 bytes)"),
            std::string::npos);

  doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  doc["accessors"][1]["count"] = 7;  // 7 × 2 bytes > the view's 12
  EXPECT_NE(
      problem(doc, files)
          .find(
              "indices accessor 1 (7 elements of 2 bytes, 2 apart, from byte 0) reaches past the end of bufferView 1 (12 bytes)"),
      std::string::npos);

  doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  doc["accessors"][1]["byteOffset"] = 2;  // 2 + 6 × 2 > 12
  EXPECT_NE(problem(doc, files).find("reaches past the end of bufferView 1"), std::string::npos);

  // A count near 2^64: the range arithmetic must not wrap around into "fits".
  doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  doc["accessors"][1]["count"] = std::uint64_t{1} << 63;
  EXPECT_NE(problem(doc, files).find("reaches past the end of bufferView 1"), std::string::npos);
}

TEST(GltfIndexCheck, HonoursAccessorByteOffsetAndViewByteStride) {
  // uint16 indices 4 bytes apart, each followed by a 2-byte filler of 999 that is not an index.
  std::string bin;
  json doc = squareU16({999, 0, 999, 1, 999, 2, 999}, "t.bin", bin);
  doc["accessors"][1]["count"] = 3;
  doc["accessors"][1]["byteOffset"] = 2;
  doc["bufferViews"][1]["byteStride"] = 4;
  Files files{{{"t.bin", bin}}};
  EXPECT_EQ(problem(doc, files), "");  // reads 0, 1, 2; skips the fillers

  doc["accessors"][1]["byteOffset"] = 0;  // now the fillers are the indices
  EXPECT_EQ(problem(doc, files),
            "t.gltf: mesh 0 'quad' primitive 0: index 999 at position 0 is out of range (the primitive has 4 vertices)");

  doc["bufferViews"][1]["byteStride"] = 1;  // less than a 2-byte index
  EXPECT_NE(problem(doc, files).find("byteStride 1 is less than an element's 2 bytes"), std::string::npos);
}

TEST(GltfIndexCheck, SparseSubstitutionsAreCheckedInPlaceOfTheValuesTheyReplace) {
  // Buffer: positions 0..47, base indices 48..59 {0,1,2,0,2,9}, then sparse targets (uint8) at
  // 60 and sparse values (uint16) at 64.
  auto build = [](std::vector<std::uint16_t> base, std::string targets, std::vector<std::uint16_t> values, std::string& bin) {
    std::string tail = targets;
    tail.resize(4, '\0');
    tail += bytesOf(values);
    json doc = squareU16(base, "t.bin", bin);
    bin.resize(60);
    bin += tail;
    bin.resize((bin.size() + 3) / 4 * 4, '\0');
    doc["buffers"][0]["byteLength"] = bin.size();
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 60}, {"byteLength", targets.size()}});
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 64}, {"byteLength", values.size() * 2}});
    doc["accessors"][1]["sparse"] = {
        {"count", values.size()}, {"indices", {{"bufferView", 2}, {"componentType", 5121}}}, {"values", {{"bufferView", 3}}}};
    return doc;
  };
  std::string bin;
  json doc = build({0, 1, 2, 0, 2, 9}, std::string{5}, {3}, bin);  // the bad 9 is replaced by 3
  Files files{{{"t.bin", bin}}};
  EXPECT_EQ(problem(doc, files), "");

  doc = build({0, 1, 2, 0, 2, 3}, std::string{1}, {8}, bin);  // a bad substitution at position 1
  files.byUri["t.bin"] = bin;
  EXPECT_EQ(problem(doc, files),
            "t.gltf: mesh 0 'quad' primitive 0: index 8 at position 1 is out of range (the primitive has 4 vertices)");

  doc = build({0, 1, 2, 0, 2, 3}, std::string{6}, {1}, bin);  // target 6 of 6 elements
  files.byUri["t.bin"] = bin;
  EXPECT_NE(problem(doc, files).find("sparse: substitution 0 targets position 6, out of range: the accessor has 6 elements"),
            std::string::npos);

  // Without a bufferView the base values are zeros, which are in range; the substitutions count.
  doc = build({0, 1, 2, 0, 2, 3}, std::string{2}, {5}, bin);
  files.byUri["t.bin"] = bin;
  doc["accessors"][1].erase("bufferView");
  EXPECT_EQ(problem(doc, files),
            "t.gltf: mesh 0 'quad' primitive 0: index 5 at position 2 is out of range (the primitive has 4 vertices)");
}

TEST(GltfIndexCheck, ChecksEveryAccessorsLayoutNotOnlyTheIndices) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  doc["accessors"][0]["count"] = 5;  // 5 × 12-byte VEC3 floats > the 48-byte view
  EXPECT_EQ(problem(doc, files),
            "t.gltf: accessor 0 (5 elements of 12 bytes, 12 apart, from byte 0) reaches past the end of bufferView 0 (48 bytes)");

  // A skin's inverseBindMatrices, MAT3 of unsigned bytes (not glTF's float, but a layout to
  // check): each column is padded to 4 bytes, so an element takes 12 bytes, not 9: 5 of them
  // (60) do not fit in 48, though 5 × 9 = 45 would.
  doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  doc["accessors"].push_back({{"bufferView", 0}, {"componentType", 5121}, {"count", 4}, {"type", "MAT3"}});
  doc["skins"] = json::array({{{"joints", {0}}, {"inverseBindMatrices", 2}}});
  EXPECT_EQ(problem(doc, files), "");  // 4 × 12 = 48 fits exactly
  doc["accessors"][2]["count"] = 5;
  EXPECT_NE(problem(doc, files).find("accessor 2 (5 elements of 12 bytes"), std::string::npos);
  json unused = doc;  // an accessor nothing names is never read, by Assimp either
  unused.erase("skins");
  EXPECT_EQ(problem(unused, files), "");
  json animated = unused;  // an animation sampler's output is read
  animated["animations"] =
      json::array({{{"samplers", json::array({{{"input", 0}, {"output", 2}}})}, {"channels", json::array()}}});
  EXPECT_NE(problem(animated, files).find("accessor 2 (5 elements of 12 bytes"), std::string::npos);

  doc["accessors"][2]["type"] = "VEC5";
  EXPECT_NE(problem(doc, files).find("accessor 2 has type 'VEC5', none of glTF's"), std::string::npos);
  doc["accessors"][2]["type"] = "MAT3";
  doc["accessors"][2]["componentType"] = 5124;
  EXPECT_NE(problem(doc, files).find("accessor 2 has componentType 5124, none of glTF's"), std::string::npos);
}

// Assimp 5.2 makes count - 2 faces of a strip: with fewer than 3 vertices that wraps around to a
// 64 GB allocation (found by fuzz_gltf_reader, a strip without attributes).
TEST(GltfIndexCheck, RefusesStripsAndFansTooShortForOneFaceAndUnknownModes) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  doc["meshes"][0]["primitives"][0]["mode"] = 5;
  EXPECT_EQ(problem(doc, files), "");  // 4 indices: a strip of 2 triangles
  doc["accessors"][1]["count"] = 2;
  EXPECT_EQ(problem(doc, files), "t.gltf: mesh 0 'quad' primitive 0: a triangle strip needs 3 vertices at least; it has 2");
  doc["meshes"][0]["primitives"][0] = {{"mode", 6}};  // no attributes at all: 0 vertices
  EXPECT_EQ(problem(doc, files), "t.gltf: mesh 0 'quad' primitive 0: a triangle fan needs 3 vertices at least; it has 0");
  doc["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 0}}}, {"mode", 3}};  // 4 positions
  EXPECT_EQ(problem(doc, files), "");
  doc["accessors"][0]["count"] = 1;
  EXPECT_EQ(problem(doc, files), "t.gltf: mesh 0 'quad' primitive 0: a line strip needs 2 vertices at least; it has 1");
  doc["meshes"][0]["primitives"][0]["mode"] = 7;
  EXPECT_NE(problem(doc, files).find("primitive 0 has mode 7, none of glTF's"), std::string::npos);
}

// The index 9 (of 4 vertices) goes unchecked where there is nothing to check it against or it
// is not what Assimp reads; the accessors' layout is still checked (and is fine).
TEST(GltfIndexCheck, SkipsWhatHasNothingToCheckHere) {
  std::string bin;
  json doc = squareU16({0, 1, 9}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  json draco = doc;  // indices in the Draco stream: Assimp decodes them, radmesh checks its output
  draco["meshes"][0]["primitives"][0]["extensions"] = {{"KHR_draco_mesh_compression", {{"bufferView", 0}}}};
  EXPECT_EQ(problem(draco, files), "");
  json noPosition = doc;  // nothing to index
  noPosition["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", 0}};
  EXPECT_EQ(problem(noPosition, files), "");
  json noIndices = doc;  // non-indexed: the vertices in order
  noIndices["meshes"][0]["primitives"][0].erase("indices");
  EXPECT_EQ(problem(noIndices, files), "");
}

TEST(GltfIndexCheck, RefusesIndicesThatAreNotUnsignedScalars) {
  std::string bin;
  json doc = squareU16({0, 1, 2}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  doc["accessors"][1]["componentType"] = 5126;
  EXPECT_NE(problem(doc, files).find("indices accessor 1 has componentType 5126; indices are 5121, 5123 or 5125"),
            std::string::npos);
  doc["accessors"][1]["componentType"] = 5123;
  doc["accessors"][1]["type"] = "VEC2";
  EXPECT_NE(problem(doc, files).find("indices accessor 1 is not of type \"SCALAR\""), std::string::npos);
  doc["accessors"][1]["type"] = "SCALAR";
  doc["meshes"][0]["primitives"][0]["indices"] = 5;
  EXPECT_NE(problem(doc, files).find("primitive 0: accessor 5 does not exist (the file has 2)"), std::string::npos);
}

TEST(GltfIndexCheck, RefusesBrokenContainersAndJson) {
  Files files;
  EXPECT_NE(problem(std::string("{\"asset\": "), files).find("t.gltf: cannot read it as glTF 2.0: its JSON cannot be parsed: "),
            std::string::npos);
  EXPECT_NE(problem(std::string("[1, 2]"), files).find("its JSON is not an object"), std::string::npos);
  // nlohmann refuses a number past the double range with out_of_range, not parse_error.
  EXPECT_NE(problem(std::string("{\"x\": 1e400}"), files)
                .find("t.gltf: cannot read it as glTF 2.0: its JSON cannot be parsed: number overflow"),
            std::string::npos);
  std::string bin;
  const std::string whole = glb(squareU16({0, 1, 2}, "", bin), &bin);
  EXPECT_NE(
      problem(whole.substr(0, 12), files, "t.glb").find("t.glb: cannot read it as glTF 2.0: the .glb container is truncated"),
      std::string::npos);
  EXPECT_NE(problem(whole.substr(0, whole.size() - 4), files, "t.glb").find("its header says"), std::string::npos);
  std::string badChunk = whole;
  badChunk[14] = '\xff';  // the JSON chunk's length (bytes 12..15) now reaches past the end
  EXPECT_NE(problem(badChunk, files, "t.glb").find("the .glb JSON chunk"), std::string::npos);
  // fuzz_gltf_reader found a header length below 20: every chunk bound wrapped round and the
  // BIN chunk's header was read far past the file.
  std::string shortHeader = whole;
  shortHeader[8] = '\x10';  // the container's length (bytes 8..11) is now 16
  shortHeader[9] = shortHeader[10] = shortHeader[11] = '\0';
  EXPECT_NE(problem(shortHeader, files, "t.glb").find("header says it is 16 bytes long, less than its header"),
            std::string::npos);
}

// Assimp's rapidjson reads up to a NUL and does not validate UTF-8; the check must see the same
// document, or a file it cannot parse would reach Assimp unchecked (fuzz_gltf_reader found a
// sparse accessor without its values' bufferView, which crashes Assimp, behind a byte 0x9C).
TEST(GltfIndexCheck, ReadsTheJsonAsAssimpDoesThroughBadUtf8AndATrailingNul) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  doc["meshes"][0]["name"] = "QUAD_NAME";
  std::string text = doc.dump();
  text.replace(text.find("QUAD_NAME"), 9, "qu\x9c\xC3(d\xED\xA0\x80");  // stray continuation, cut pair, surrogate
  EXPECT_EQ(problem(text, files), "");
  // Now something to find behind the bad bytes: the positions' sparse part lacks its values' view.
  doc["accessors"][0]["sparse"] = {
      {"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5123}}}, {"values", {{"bufferVIEW", 1}}}};
  text = doc.dump();
  text.replace(text.find("bufferVIEW"), 10,
               "buff\x9c\x9c\xF5"
               "erView");
  EXPECT_NE(problem(text, files).find("accessor 0 sparse values has no \"bufferView\""), std::string::npos)
      << problem(text, files);
  EXPECT_NE(problem(doc.dump() + std::string("\0{[garbage", 10), files).find("sparse values has no"), std::string::npos);
}

// rapidjson (Assimp) finds the first of repeated keys; the check must read that one too.
TEST(GltfIndexCheck, TheFirstOfRepeatedKeysCountsAsInAssimp) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "t.bin", bin);
  Files files{{{"t.bin", bin}}};
  std::string text = doc.dump();
  const std::string indices = "\"indices\":1";
  ASSERT_NE(text.find(indices), std::string::npos);
  // The first "indices" names the POSITION accessor (VEC3): refused; the repeated one is fine.
  std::string first = text;
  first.replace(first.find(indices), indices.size(), "\"indices\":0,\"indices\":1");
  EXPECT_NE(problem(first, files).find("indices accessor 0 is not of type \"SCALAR\""), std::string::npos)
      << problem(first, files);
  std::string second = text;
  second.replace(second.find(indices), indices.size(), "\"indices\":1,\"indices\":0");
  EXPECT_EQ(problem(second, files), "");
  // Inside a skipped repeated value, keys of deeper objects do not leak into their parents.
  std::string nested = text;
  nested.replace(nested.find(indices), indices.size(),
                 "\"indices\":1,\"extras\":{\"a\":{\"indices\":5}},\"extras\":{\"indices\":7}");
  EXPECT_EQ(problem(nested, files), "");
}

TEST(GltfIndexCheck, RefusesJsonNestedDeeperThanAssimpsParserShouldRecurse) {
  Files files;
  const std::string deep =
      "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(1200, '[') + std::string(1200, ']') + "}";
  EXPECT_NE(
      problem(deep, files).find("t.gltf: cannot read it as glTF 2.0: its JSON nests arrays and objects deeper than 1000 levels"),
      std::string::npos);
  const std::string fine =
      "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(100, '[') + std::string(100, ']') + "}";
  EXPECT_EQ(problem(fine, files), "");
}

TEST(GltfIndexCheck, ReadsEmissiveStrengthFromTheJsonOfAGltfAndAGlb) {
  std::string bin;
  json doc = squareU16({0, 1, 2}, "", bin);
  doc["materials"] = json::array(
      {{{"name", "a"}}, {{"name", "b"}, {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.5}}}}}}});
  EXPECT_EQ(Document(doc.dump(), "t.gltf").emissiveStrengths(), (std::vector<double>{1, 4.5}));
  EXPECT_EQ(Document(glb(doc, &bin), "t.glb").emissiveStrengths(), (std::vector<double>{1, 4.5}));
}

// Through readScene, with the files on disk: Assimp reads the file, then the check refuses it.
class GltfIndexCheckOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("radmesh-gltf-index-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  static std::string refusal(const fs::path& scene) {
    try {
      SceneLighting lighting;
      lighting.sky = Rgb::grey(1);
      readScene(scene, lighting);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(GltfIndexCheckOnDisk, ValidSquareReadsAndOneBadIndexIsRefusedNamingTheFile) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "my square.bin", bin);
  write("my square.bin", bin);
  EXPECT_EQ(refusal(write("ok.gltf", doc.dump())), "");  // the uri as written, as Assimp opens it

  // Assimp 5.2 alone would drop the second triangle and read one.
  doc = squareU16({0, 1, 2, 0, 2, 7}, "bad.bin", bin);
  write("bad.bin", bin);
  const fs::path scene = write("bad.gltf", doc.dump());
  EXPECT_EQ(refusal(scene),
            scene.string() + ": mesh 0 'quad' primitive 0: index 7 at position 5 is out of range (the primitive has 4 vertices)");
}

TEST_F(GltfIndexCheckOnDisk, BadIndexInAGlbIsRefused) {
  std::string bin;
  const json doc = squareU16({0, 1, 2, 0, 2, 5}, "", bin);
  const fs::path scene = write("bad.glb", glb(doc, &bin));
  EXPECT_EQ(refusal(scene),
            scene.string() + ": mesh 0 'quad' primitive 0: index 5 at position 5 is out of range (the primitive has 4 vertices)");
}

// The check runs before Assimp reads the file, so its messages (naming the buffer) come first.
TEST_F(GltfIndexCheckOnDisk, TruncatedBinAndAnAccessorPastItsViewAreRefused) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "short.bin", bin);
  write("short.bin", bin.substr(0, 50));
  fs::path scene = write("short.gltf", doc.dump());
  EXPECT_EQ(refusal(scene), scene.string() +
                                ": mesh 0 'quad' primitive 0: indices accessor 1: buffer 0 is truncated: its file 'short.bin' "
                                "holds 50 bytes, its byteLength says 60");

  doc = squareU16({0, 1, 2, 0, 2, 3}, "whole.bin", bin);
  write("whole.bin", bin);
  doc["accessors"][1]["count"] = 9;  // 18 bytes from a 12-byte view, past the 60-byte buffer
  scene = write("past.gltf", doc.dump());
  EXPECT_NE(refusal(scene).find("past.gltf: mesh 0 'quad' primitive 0: indices accessor 1 (9 elements"), std::string::npos)
      << refusal(scene);
}

// Assimp 5.2 follows a sparse part without its values' bufferView into a null pointer (found
// by fuzz_gltf_reader): the check must refuse it first, for any accessor.
TEST_F(GltfIndexCheckOnDisk, SparseWithoutItsValuesBufferViewIsRefusedBeforeAssimpReadsIt) {
  std::string bin;
  json doc = squareU16({0, 1, 2, 0, 2, 3}, "s.bin", bin);
  write("s.bin", bin);
  doc["accessors"][0]["sparse"] = {
      {"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5123}}}, {"values", json::object()}};
  const fs::path scene = write("sparse.gltf", doc.dump());
  EXPECT_EQ(refusal(scene), scene.string() + ": accessor 0 sparse values has no \"bufferView\"");
  // A member of the wrong JSON type elsewhere in the accessor (which alone the check leaves to
  // Assimp) must not skip the sparse check: Assimp reads on into the missing view (fuzz finding:
  // the sparse indices' componentType was 5.121).
  doc["accessors"][0]["sparse"]["indices"]["componentType"] = 5.121;
  doc["accessors"][0]["componentType"] = "5126";
  const fs::path mistyped = write("mistyped.gltf", doc.dump());
  EXPECT_EQ(refusal(mistyped), mistyped.string() + ": accessor 0 sparse values has no \"bufferView\"");
  doc["accessors"][0]["sparse"]["values"]["bufferView"] = 7;
  const fs::path absent = write("absent.gltf", doc.dump());
  EXPECT_EQ(refusal(absent), absent.string() + ": accessor 0 sparse values: bufferView 7 does not exist (the file has 2)");
}

// Assimp 5.2 allocates what a .glb's JSON chunk length says (2 GB here, found by
// fuzz_gltf_reader): the container is refused before Assimp sees it; broken JSON likewise.
TEST_F(GltfIndexCheckOnDisk, BrokenContainerOrJsonIsRefusedBeforeAssimp) {
  std::string bin;
  std::string bytes = glb(squareU16({0, 1, 2}, "", bin), &bin);
  bytes[15] = '\x80';  // JSON chunk length + 2^31
  fs::path scene = write("huge.glb", bytes);
  EXPECT_TRUE(refusal(scene).starts_with(scene.string() + ": cannot read it as glTF 2.0: the .glb JSON chunk ("))
      << refusal(scene);
  scene = write("cut.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [\n");
  EXPECT_TRUE(refusal(scene).starts_with(scene.string() + ": cannot read it as glTF 2.0: its JSON cannot be parsed: "))
      << refusal(scene);
}

// A missing .bin is Assimp's to name (the check defers it).
TEST_F(GltfIndexCheckOnDisk, MissingBinKeepsAssimpsMessage) {
  std::string bin;
  const fs::path scene = write("nobin.gltf", squareU16({0, 1, 2}, "nowhere.bin", bin).dump());
  EXPECT_EQ(refusal(scene),
            scene.string() + ": cannot read it as glTF 2.0: GLTF: could not open referenced file \"nowhere.bin\"");
}

}  // namespace
}  // namespace radmesh::gltf
