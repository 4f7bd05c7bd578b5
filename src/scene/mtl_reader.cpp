// MTL reading: Kd and Ke per material, range-checked.
#include "scene/mtl_reader.h"

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <vector>

#include "scene/obj_lexer.h"

namespace radmesh::obj {
namespace {

// Ke channels <= 1e20 keep radiosity B <= E/(1 - ρ) far inside float range; an emitter's
// strongest channel >= 1e-20 keeps its radiosity a normal float (not written as 0).
constexpr double kMaxEmission = 1e20;
constexpr double kMinEmission = 1e-20;

// Kd / Ke take one grey value or an r g b triple.
Rgb parseColour(const std::vector<std::string_view>& words, const Where& where, const std::string& key,
                const std::string& meaning) {
  std::size_t n = words.size() - 1;
  if (n >= 1 && (words[1] == "spectral" || words[1] == "xyz")) {
    where.fail(key + " " + std::string(words[1]) + " is not supported; give " + key + " as r g b numbers");
  }
  if (n != 1 && n != 3) {
    where.fail(key + " (" + meaning + ") needs 1 or 3 numbers (grey, or r g b); got " + std::to_string(n));
  }
  double c[3];
  for (std::size_t i = 0; i < 3; ++i) {
    c[i] = parseNumber(words[n == 1 ? 1 : 1 + i], where, key + " " + meaning);
  }
  return {c[0], c[1], c[2]};
}

}  // namespace

void parseMtl(std::istream& in, const std::string& mtlName, std::map<std::string, MtlEntry>& materials) {
  static const char* kChannel[3] = {"r", "g", "b"};
  std::string text;
  Where where{&mtlName, 0};
  MtlEntry* current = nullptr;
  while (readLine(in, text)) {
    ++where.line;
    std::string_view line = text;
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    auto words = splitWords(line);
    if (words.empty()) continue;
    std::string_view key = words[0];
    if (key == "newmtl") {
      // An empty name is what Blender writes for an unnamed material; `usemtl` with nothing
      // after it selects it.
      std::string name(restAfterKeyword(line, key));
      if (auto it = materials.find(name); it != materials.end()) {
        where.fail("material " + inQuotes(name) + " is defined twice (first at " + it->second.file + ":" +
                   std::to_string(it->second.line) + "); material names must be unique");
      }
      MtlEntry& entry = materials[name];
      entry.material.name = name;
      entry.file = mtlName;
      entry.line = where.line;
      current = &entry;
    } else if (key == "map_Kd") {
      if (!current) where.fail("map_Kd before any newmtl; start each material with newmtl <name>");
      // Options (-s u v w, -o ..., -bm b, ...) come before the file name; without options the
      // rest of the line is the name, which may hold spaces.
      std::string file(words.size() >= 2 && words[1].front() == '-' ? words.back() : restAfterKeyword(line, key));
      if (file.empty()) where.fail("map_Kd needs a texture file name");
      std::replace(file.begin(), file.end(), '\\', '/');  // Windows exporters write .\tex.jpg
      current->texture = std::filesystem::path(file).lexically_normal().generic_string();
      current->textureLine = where.line;
    } else if (key == "Kd" || key == "Ke") {
      if (!current) where.fail(std::string(key) + " before any newmtl; start each material with newmtl <name>");
      if (key == "Kd") {
        Rgb rho = parseColour(words, where, "Kd", "diffuse reflectance");
        const double c[3] = {rho.r, rho.g, rho.b};
        for (int i = 0; i < 3; ++i) {
          if (!(c[i] >= 0)) {
            std::ostringstream msg;
            msg << "Kd (diffuse reflectance) channel " << kChannel[i] << " = " << c[i]
                << " is negative; reflectance must be >= 0 (values >= 1 are clamped below 1)";
            where.fail(msg.str());
          }
        }
        current->material.reflectance = rho;
        current->hasKd = true;
      } else {
        Rgb le = parseColour(words, where, "Ke", "emitted radiance");
        const double c[3] = {le.r, le.g, le.b};
        for (int i = 0; i < 3; ++i) {
          if (c[i] < 0) {
            std::ostringstream msg;
            msg << "Ke (emitted radiance) channel " << kChannel[i] << " = " << c[i] << " is negative; emission must be >= 0";
            where.fail(msg.str());
          }
        }
        for (int i = 0; i < 3; ++i) {
          if (c[i] > kMaxEmission) {
            std::ostringstream msg;
            msg << "Ke (emitted radiance) channel " << kChannel[i] << " = " << c[i] << " is above " << kMaxEmission
                << "; larger emission overflows the radiosity written to the outputs";
            where.fail(msg.str());
          }
        }
        if (const double strongest = std::max({c[0], c[1], c[2]}); strongest > 0 && strongest < kMinEmission) {
          std::ostringstream msg;
          msg << "Ke (emitted radiance) " << strongest << " is below " << kMinEmission
              << "; an emitter this faint underflows the outputs' float radiosity (use Ke 0 for no emission)";
          where.fail(msg.str());
        }
        // A Lambertian surface of radiance Le has exitance (radiosity) π·Le.
        current->material.emission = std::numbers::pi * le;
      }
    }
    // All other MTL keys (Ka, Ks, Ns, Ni, d, Tr, illum, Tf, map_* but map_Kd, ...) do not affect
    // diffuse radiosity.
  }
  if (in.bad()) throw InputError(mtlName, 0, "read error while reading the material library");
}

}  // namespace radmesh::obj
