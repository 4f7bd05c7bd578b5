// libFuzzer target for the OBJ/MTL reader: the input is an OBJ, optionally followed by the
// separator line "@@mtl@@" and the text served as every material library it names.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.h"
#include "scene/obj_reader.h"

namespace {

constexpr std::string_view kSeparator = "\n@@mtl@@\n";

/// A violated promise of parseObj's contract: abort so libFuzzer keeps the input.
void require(bool condition) {
  if (!condition) __builtin_trap();
}

/// What obj_reader.h promises about a scene it returns.
void checkScene(const radmesh::Scene& scene) {
  require(!scene.patches.empty());
  bool lit = false;
  for (const auto& p : scene.positions) require(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
  for (const auto& patch : scene.patches) {
    require(patch.cornerCount == 3 || patch.cornerCount == 4);
    for (int k = 0; k < patch.cornerCount; ++k) require(patch.corners[k] < scene.positions.size());
    require(patch.material < scene.materials.size());
    require(patch.area > 0 && std::isfinite(patch.area));
    require(std::fabs(patch.normal.norm() - 1) < 1e-9);
    lit = lit || scene.materials[patch.material].isEmitter();
  }
  for (const auto& m : scene.materials) {
    for (double c : {m.reflectance.r, m.reflectance.g, m.reflectance.b}) require(c >= 0 && c < 1);
    for (double c : {m.emission.r, m.emission.g, m.emission.b}) require(c >= 0 && std::isfinite(c));
  }
  require(lit);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = input.find(kSeparator);
  const std::string obj(input.substr(0, cut));
  const bool hasMtl = cut != std::string_view::npos;
  const std::string mtl = hasMtl ? std::string(input.substr(cut + kSeparator.size())) : std::string();
  // Without a separator every library is missing: the "cannot open" path gets fuzzed too.
  const radmesh::MtlOpener opener = [&](const std::string&) -> std::unique_ptr<std::istream> {
    if (!hasMtl) return nullptr;
    return std::make_unique<std::istringstream>(mtl);
  };
  std::istringstream in(obj);
  try {
    checkScene(radmesh::parseObj(in, "fuzz.obj", opener));
  } catch (const radmesh::InputError&) {
    // Bad input, reported as the reader promises. Any other exception escapes: a finding.
  }
  return 0;
}
