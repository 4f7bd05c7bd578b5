// libFuzzer target for the batch manifest parser: any input must parse or throw InputError,
// never crash, hang or throw anything else; a parsed manifest must be self-consistent.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "app/manifest.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Both readings: as a .json manifest and as a list of paths (the first byte decides then).
  for (const bool asJson : {true, false}) {
    try {
      const radmesh::app::Manifest m = radmesh::app::parseManifest(text, "fuzz.json", "/nonexistent-fuzz-base", asJson);
      for (std::size_t i = 0; i < m.scenes.size(); ++i) {
        const auto& s = m.scenes[i];
        // Names become folder names: the parser must have refused anything else.
        if (s.name.empty() || s.name.front() == '.' || s.name.find('/') != std::string::npos) std::abort();
        if (!s.settings.is_object() && !s.settings.is_null()) std::abort();
      }
      if (!m.defaults.is_object()) std::abort();
    } catch (const radmesh::InputError&) {
      // Bad input, reported properly.
    }
  }
  return 0;
}
