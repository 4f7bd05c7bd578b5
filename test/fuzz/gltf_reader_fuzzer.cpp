// libFuzzer target for the glTF 2.0 path through Assimp (readScene on a .gltf or .glb): the input is the file,
// optionally followed by the separator line "@@bin@@" and the bytes served as "buffer.bin" beside it.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "core/error.h"
#include "scene/scene_reader.h"

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSeparator = "\n@@bin@@\n";

/// A violated promise of readScene's contract: abort so libFuzzer keeps the input.
void require(bool condition) {
  if (!condition) __builtin_trap();
}

/// What assimp_reader.h promises about a scene it returns (every patch a triangle; lit, since
/// the fuzzer always gives a sky).
void checkScene(const radmesh::Scene& scene) {
  require(!scene.patches.empty());
  for (const auto& p : scene.positions) require(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
  for (const auto& patch : scene.patches) {
    require(patch.cornerCount == 3);
    for (int k = 0; k < patch.cornerCount; ++k) require(patch.corners[k] < scene.positions.size());
    require(patch.material < scene.materials.size());
    require(patch.area > 0 && std::isfinite(patch.area));
    require(std::fabs(patch.normal.norm() - 1) < 1e-9);
  }
  for (const auto& m : scene.materials) {
    for (double c : {m.reflectance.r, m.reflectance.g, m.reflectance.b}) require(c >= 0 && c < 1);
    for (double c : {m.emission.r, m.emission.g, m.emission.b}) require(c >= 0 && std::isfinite(c));
  }
  for (const auto& c : scene.cameras) require(c.position.allFinite() && c.direction.allFinite() && c.up.allFinite());
}

/// This process's scratch directory (the reader takes a path; Assimp opens buffers beside it),
/// removed when the fuzzer exits.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("radmesh-fuzz-gltf-" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

const fs::path& scratch() {
  static const Scratch s;
  return s.dir;
}

void write(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = input.find(kSeparator);
  const std::string_view file = input.substr(0, cut);
  const fs::path bin = scratch() / "buffer.bin";
  std::error_code ignored;
  // Without a separator the buffer file is missing: the "cannot open" path gets fuzzed too.
  if (cut != std::string_view::npos)
    write(bin, input.substr(cut + kSeparator.size()));
  else
    fs::remove(bin, ignored);
  // The GLB magic picks .glb, anything else is offered as JSON text (.gltf).
  const fs::path scene = scratch() / (file.starts_with("glTF") ? "fuzz.glb" : "fuzz.gltf");
  write(scene, file);
  radmesh::SceneLighting lighting;
  lighting.sky = radmesh::Rgb::grey(1);  // so an unlit model goes on to the end of the reader
  try {
    checkScene(radmesh::readScene(scene, lighting));
  } catch (const radmesh::InputError&) {
    // Bad input, reported as the reader promises. Any other exception escapes: a finding.
  }
  fs::remove(scene, ignored);
  return 0;
}
