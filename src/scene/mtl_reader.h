// MTL reading: the diffuse reflectance (Kd) and emission (Ke) of each newmtl, with file:line errors.
#pragma once

#include <cstddef>
#include <istream>
#include <map>
#include <string>

#include "scene/scene.h"

namespace radmesh::obj {

/// One material of a library and where it was defined (for "defined twice" messages).
/// material.reflectance is Kd as written (>= 0, possibly >= 1): the OBJ reader multiplies it
/// by the texture's mean and clamps it once the texture is known.
struct MtlEntry {
  Material material;
  std::string file;
  std::size_t line = 0;
  bool hasKd = false;
  std::string texture;          ///< map_Kd file name ('\\' turned into '/'), empty if none
  std::size_t textureLine = 0;  ///< line of the map_Kd statement
};

/// Reads the material library `in` (named mtlName in messages) into materials, keyed by name.
/// Kd (diffuse reflectance, each channel finite and >= 0) and Ke (radiance; each channel in
/// [0, 1e20], the strongest 0 or >= 1e-20, stored as exitance π·Ke) take a grey value or r g b;
/// map_Kd records its texture file (the last word when options precede it); every other key
/// (Ka Ks Ns Ni d Tr illum Tf, other map_*, ...) is ignored. `newmtl` with an empty name
/// defines the material named "" (Blender writes it for an unnamed material). Throws
/// InputError at file:line for a bad value, a key before any newmtl or a name defined twice
/// (also across libraries). O(size of the library).
void parseMtl(std::istream& in, const std::string& mtlName, std::map<std::string, MtlEntry>& materials);

}  // namespace radmesh::obj
