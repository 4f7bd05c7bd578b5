// MTL reading: the diffuse reflectance (Kd) and emission (Ke) of each newmtl, with file:line errors.
#pragma once

#include <cstddef>
#include <istream>
#include <map>
#include <string>

#include "scene/scene.h"

namespace radmesh::obj {

/// One material of a library and where it was defined (for "defined twice" messages).
struct MtlEntry {
  Material material;
  std::string file;
  std::size_t line = 0;
};

/// Reads the material library `in` (named mtlName in messages) into materials, keyed by name.
/// Kd (diffuse reflectance, each channel in [0, 1)) and Ke (radiance; each channel in
/// [0, 1e20], the strongest 0 or >= 1e-20, stored as exitance π·Ke) take a grey value or r g b;
/// every other key is ignored. Throws InputError at file:line for a bad value, a key before any
/// newmtl or a name defined twice (also across libraries). O(size of the library).
void parseMtl(std::istream& in, const std::string& mtlName, std::map<std::string, MtlEntry>& materials);

}  // namespace radmesh::obj
