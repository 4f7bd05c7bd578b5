// The OBJ parser: statements -> validated planar patches (lexer, MTL, geometry, vertex sharing beside it).
#include "scene/obj_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "scene/reader_rules.h"
#include "scene/mtl_reader.h"
#include "scene/obj_lexer.h"
#include "scene/polygon_triangulation.h"
#include "scene/texture_mean.h"
#include "scene/vertex_sharing.h"

namespace radmesh {
namespace {

// Planarity tolerance relative to the polygon's own diameter d (so it does not depend on units):
// max distance from the best-fit plane, × d. The area and coordinate limits are reader_rules.h's;
// the emission limits the MTL reader's (mtl_reader.cpp).
constexpr double kPlanarityTolerance = 1e-4;

// The lexer, MTL reader, polygon geometry and vertex sharing (obj_lexer.h, mtl_reader.h,
// polygon_triangulation.h, vertex_sharing.h).
using namespace obj;

// --- aggregated warnings -------------------------------------------------------------------

struct Aggregate {
  std::size_t count = 0;
  std::string first;
  void add(const Where& w) {
    if (count++ == 0) first = w.str();
  }
};

// --- the OBJ parser ------------------------------------------------------------------------

class ObjParser {
 public:
  ObjParser(const std::string& objName, const MtlOpener& openMtl, const SceneLighting& lighting)
      : objName_(objName), openMtl_(openMtl), lighting_(lighting) {
    where_ = {&objName_, 0};
  }

  Scene parse(std::istream& in) {
    std::string text;
    while (readLine(in, text)) {
      ++where_.line;
      if (!encodingChecked_ && !text.empty()) {
        checkEncoding(text);
        encodingChecked_ = true;
        if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // a UTF-8 byte-order mark (Windows tools)
      }
      statement(text);
    }
    if (in.bad()) throw InputError(objName_, 0, "read error while reading the scene file");
    return finish();
  }

 private:
  // OBJ is ASCII/UTF-8 text. A UTF-16/32 file would otherwise read as NUL-riddled unknown
  // statements and end in a puzzling "no faces"; its byte-order mark, or the NUL bytes beside
  // the first characters of its first non-empty line (every OBJ line starts with an ASCII
  // keyword or '#'), give it away.
  void checkEncoding(const std::string& first) const {
    auto at = [&](std::size_t i) { return i < first.size() ? static_cast<unsigned char>(first[i]) : 0x100u; };
    const char* encoding = nullptr;
    if ((at(0) == 0xFF && at(1) == 0xFE && at(2) == 0 && at(3) == 0) || (at(0) == 0 && at(1) == 0 && at(2) == 0xFE && at(3) == 0xFF))
      encoding = "UTF-32";
    else if ((at(0) == 0xFF && at(1) == 0xFE) || (at(0) == 0xFE && at(1) == 0xFF))
      encoding = "UTF-16";
    else if (at(0) != 0 && at(0) < 0x80 && at(1) == 0 && at(2) == 0 && at(3) == 0)
      encoding = "UTF-32";  // little-endian without a byte-order mark
    else if (at(0) == 0 && at(1) == 0 && at(2) == 0 && at(3) != 0 && at(3) < 0x80)
      encoding = "UTF-32";  // big-endian without a byte-order mark
    else if ((at(0) != 0 && at(0) < 0x80 && at(1) == 0 && at(2) != 0 && at(3) == 0) || (at(0) == 0 && at(1) != 0 && at(1) < 0x80 && at(2) == 0))
      encoding = "UTF-16";
    if (encoding) {
      where_.fail(std::string("the file is ") + encoding +
                  " encoded text; OBJ files must be ASCII or UTF-8 (convert it, e.g. iconv -f " + encoding + " -t UTF-8)");
    }
  }

  void statement(const std::string& text) {
    std::string_view line = text;
    std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) {
      comment(line.substr(hash + 1));
      line = line.substr(0, hash);
    }
    auto words = splitWords(line);
    if (words.empty()) return;
    std::string_view key = words[0];
    if (key == "v") {
      vertex(words);
    } else if (key == "vt") {
      numbers(words, 1, 3, "texture coordinate (vt u [v [w]])");
      ++texCoordCount_;
    } else if (key == "vn") {
      numbers(words, 3, 3, "normal (vn x y z)");
      ++normalCount_;
    } else if (key == "f") {
      face(words);
    } else if (key == "usemtl") {
      useMaterial(restAfterKeyword(line, key));
    } else if (key == "mtllib") {
      if (words.size() < 2) where_.fail("mtllib needs at least one material library file name");
      for (std::size_t i = 1; i < words.size(); ++i) loadLibrary(words[i]);
    } else if (key == "o" || key == "g" || key == "s") {
      // Object/group names and smoothing groups do not change diffuse radiosity geometry.
    } else {
      auto& agg = unknown_[std::string(key)];
      agg.add(where_);
    }
  }

  void comment(std::string_view body) {
    auto words = splitWords(body);
    if (words.size() >= 2 && words[0] == "radmesh" && words[1] == "units") {
      units(words);
      return;
    }
    if (words.size() < 2 || words[0] != "radmesh" || words[1] != "camera") return;
    if (words.size() != 12) {
      where_.fail("radmesh camera needs 10 numbers: px py pz dx dy dz ux uy uz vfov_degrees; got " +
                  std::to_string(words.size() - 2));
    }
    double v[10];
    for (int i = 0; i < 10; ++i) v[i] = parseNumber(words[2 + i], where_, "camera value");
    Camera cam;
    cam.position = {v[0], v[1], v[2]};
    Vec3 dir(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
    if (dir.norm() == 0) where_.fail("camera direction is zero; give a non-zero view direction");
    if (up.norm() == 0) where_.fail("camera up vector is zero; give a non-zero up vector");
    cam.direction = dir.normalized();
    cam.up = up.normalized();
    if (std::fabs(cam.direction.dot(cam.up)) > 0.9999) {
      where_.fail("camera up vector is parallel to the view direction; it must not be");
    }
    if (!(v[9] > 0 && v[9] < 180)) {
      where_.fail("camera vertical field of view must be in (0, 180) degrees; got " + std::string(words[11]));
    }
    cam.verticalFovDegrees = v[9];
    cameras_.push_back(cam);
  }

  // `# radmesh units mm`: the unit of the positions, so outputs can be written in another
  // (glTF is in metres). One unit per file: a second, different one is an error.
  void units(const std::vector<std::string_view>& words) {
    std::string names;
    for (const LengthUnit& u : lengthUnits()) names += (names.empty() ? "" : ", ") + std::string(u.name);
    if (words.size() != 3) where_.fail("radmesh units needs one unit name (" + names + ")");
    const std::optional<LengthUnit> unit = lengthUnitFromName(words[2]);
    if (!unit) where_.fail("radmesh units: unknown unit '" + std::string(words[2]) + "' (allowed: " + names + ")");
    if (unit_ && unit_->name != unit->name)
      where_.fail("radmesh units " + std::string(unit->name) + " contradicts the earlier radmesh units " +
                  std::string(unit_->name));
    unit_ = unit;
  }

  void numbers(const std::vector<std::string_view>& words, std::size_t minCount, std::size_t maxCount, const std::string& what) {
    std::size_t n = words.size() - 1;
    if (n < minCount || n > maxCount) {
      std::string allowed =
          minCount == maxCount ? std::to_string(minCount) : std::to_string(minCount) + " to " + std::to_string(maxCount);
      where_.fail(what + " needs " + allowed + " numbers; got " + std::to_string(n));
    }
    for (std::size_t i = 1; i < words.size(); ++i) parseNumber(words[i], where_, what);
  }

  void vertex(const std::vector<std::string_view>& words) {
    std::size_t n = words.size() - 1;
    if (n != 3 && n != 6) {
      where_.fail("vertex needs 3 coordinates (v x y z), optionally followed by an r g b colour; got " + std::to_string(n) +
                  " numbers");
    }
    Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = parseNumber(words[1 + i], where_, "vertex coordinate");
    for (int i = 0; i < 3; ++i) {
      if (std::fabs(p[i]) > kMaxCoordinate) {
        where_.fail("vertex coordinate " + inQuotes(words[1 + i]) +
                    " is too large; coordinates must be within -1e15..1e15 (rescale the scene's units)");
      }
    }
    for (std::size_t i = 4; i < words.size(); ++i) parseNumber(words[i], where_, "vertex colour");
    vertices_.addObjVertex(p);
  }

  // Resolves a 1-based or negative (relative) OBJ index to a 0-based one.
  std::size_t resolveIndex(std::string_view token, std::size_t count, const char* kind, const char* statement) {
    long long i = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), i);
    if (ec != std::errc() || end != token.data() + token.size()) {
      where_.fail("cannot read " + inQuotes(token) + " as a " + kind + " index; indices are whole numbers");
    }
    if (i == 0) {
      where_.fail(std::string(kind) +
                  " index 0 is not allowed: OBJ indices start at 1 (or are negative, "
                  "counting back from the last " +
                  statement + ")");
    }
    long long n = static_cast<long long>(count);
    if (n == 0) {
      where_.fail(std::string(kind) + " index " + std::string(token) + " is out of range: there are no " + statement +
                  " statements before this face");
    }
    if (i > n || i < -n) {
      where_.fail(std::string(kind) + " index " + std::string(token) + " is out of range: " + std::to_string(n) + " " +
                  statement + " statements so far, so indices must be 1.." + std::to_string(n) + " or -1..-" + std::to_string(n));
    }
    return static_cast<std::size_t>(i > 0 ? i - 1 : n + i);
  }

  void face(const std::vector<std::string_view>& words) {
    if (vertices_.objPositions().empty()) {
      where_.fail("face before any vertex: 'f' may only refer to 'v' lines that come before it");
    }
    if (words.size() - 1 < 3) {
      where_.fail("face has " + std::to_string(words.size() - 1) + " vertices; a face needs at least 3");
    }
    if (material_) {
      faceMaterial_ = *material_;
    } else {
      // Exporters write faces without usemtl for an untextured model: give them the default.
      noMaterial_.add(where_);
      faceMaterial_ = materialIndex(kDefaultMaterialName, true);
    }
    std::vector<std::size_t> idx;
    idx.reserve(words.size() - 1);
    for (std::size_t k = 1; k < words.size(); ++k) {
      std::string_view ref = words[k];
      std::string_view parts[3];
      int partCount = 0;
      std::size_t start = 0;
      bool tooMany = false;
      for (std::size_t i = 0; i <= ref.size(); ++i) {
        if (i == ref.size() || ref[i] == '/') {
          if (partCount == 3) {
            tooMany = true;
            break;
          }
          parts[partCount++] = ref.substr(start, i - start);
          start = i + 1;
        }
      }
      // Allowed: v, v/vt, v//vn, v/vt/vn.
      bool ok = !tooMany && !parts[0].empty() && (partCount != 2 || !parts[1].empty()) && (partCount != 3 || !parts[2].empty());
      if (!ok) {
        where_.fail("bad face vertex " + inQuotes(ref) + "; allowed forms are v, v/vt, v//vn and v/vt/vn");
      }
      idx.push_back(resolveIndex(parts[0], vertices_.objPositions().size(), "vertex", "v"));
      if (partCount >= 2 && !parts[1].empty()) resolveIndex(parts[1], texCoordCount_, "texture coordinate", "vt");
      if (partCount == 3) resolveIndex(parts[2], normalCount_, "normal", "vn");
    }
    polygon(idx);
  }

  void polygon(std::vector<std::size_t> idx) {
    // A corner at the same point as the one before it adds a zero-length edge: drop it. A point
    // repeated further apart is kept: a keyhole polygon walks its bridge edge twice.
    std::vector<Vec3> p;
    std::vector<std::size_t> kept;
    p.reserve(idx.size());
    for (std::size_t i : idx) {
      const Vec3& x = vertices_.objPositions()[i];
      if (!p.empty() && p.back() == x) continue;
      p.push_back(x);
      kept.push_back(i);
    }
    while (p.size() > 1 && p.front() == p.back()) {
      p.pop_back();
      kept.pop_back();
    }
    if (kept.size() != idx.size()) repeatedCorner_.add(where_);
    if (p.size() < 3) {
      degenerate_.add(where_);
      return;
    }
    idx = std::move(kept);
    const double d = diameter(p);
    const Vec3 newell = newellVector(p);
    const double area = 0.5 * newell.norm();
    if (!(area > kDegenerateArea * d * d)) {
      degenerate_.add(where_);
      return;
    }
    const Vec3 n = newell / newell.norm();
    if (p.size() == 3) {
      emit(idx, {0, 1, 2}, 3, n, area);
      return;
    }
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& q : p) centroid += q;
    centroid /= static_cast<double>(p.size());
    double offPlane = 0;
    for (const Vec3& q : p) offPlane = std::max(offPlane, std::fabs((q - centroid).dot(n)));
    const bool planar = offPlane <= kPlanarityTolerance * d;

    // Project onto the best-fit plane with a right-handed basis (u, v, n): the polygon is then
    // counter-clockwise in 2D, so convex corners have positive turn.
    Vec3 u = (std::fabs(n.x()) < 0.9 ? n.cross(Vec3::UnitX()) : n.cross(Vec3::UnitY())).normalized();
    Vec3 v = n.cross(u);
    std::vector<Vec2> q;
    q.reserve(p.size());
    for (const Vec3& x : p) q.emplace_back((x - centroid).dot(u), (x - centroid).dot(v));
    const double areaEps = kDegenerateArea * d * d;
    bool convex = true;
    double turning = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      Vec2 e0 = q[(i + 1) % q.size()] - q[i], e1 = q[(i + 2) % q.size()] - q[(i + 1) % q.size()];
      double c = cross2(e0, e1);
      if (c <= areaEps) convex = false;
      turning += std::atan2(c, e0.dot(e1));
    }
    // A star polygon turns every corner the same way but winds twice: not convex.
    if (std::fabs(turning - 2 * std::numbers::pi) > 1e-6) convex = false;

    if (planar && convex && p.size() == 4) {
      emit(idx, {0, 1, 2, 3}, 4, n, area);
      return;
    }

    std::vector<std::array<int, 3>> tris;
    if (convex && p.size() == 4) {
      // Non-planar but convex in projection: cut along the shorter diagonal (flatter triangles).
      if ((p[0] - p[2]).squaredNorm() <= (p[1] - p[3]).squaredNorm())
        tris = {{0, 1, 2}, {0, 2, 3}};
      else
        tris = {{0, 1, 3}, {1, 2, 3}};
    } else if (convex) {
      for (int i = 1; i + 1 < static_cast<int>(p.size()); ++i) tris.push_back({0, i, i + 1});
    } else {
      tris = earClip(q, areaEps);
      if (tris.empty()) {
        untriangulated_.add(where_);
        return;
      }
    }
    split_.add(where_);
    for (const auto& t : tris) {
      Vec3 c = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
      double a = 0.5 * c.norm();
      if (!(a > areaEps)) continue;  // a sliver from collinear corners carries no area
      emit(idx, {t[0], t[1], t[2], 0}, 3, c / c.norm(), a);
    }
  }

  // Adds one patch; corners are OBJ vertex ids picked from idx by `which`.
  void emit(const std::vector<std::size_t>& idx, std::array<int, 4> which, int count, const Vec3& normal, double area) {
    Patch patch;
    patch.cornerCount = static_cast<std::uint8_t>(count);
    patch.material = faceMaterial_;
    patch.normal = normal;
    patch.area = area;
    patch.sourceLine = static_cast<std::uint32_t>(where_.line);
    for (int k = 0; k < count; ++k) patch.corners[k] = vertices_.sceneIndex(idx[which[k]], faceMaterial_, normal);
    patches_.push_back(patch);
  }

  // usemtl selects a material by name; what the name means (Kd, Ke, texture, or the default for
  // a name no library defines) is settled in finish(), so an mtllib after the usemtl that
  // needs it (as some exporters write) still counts.
  void useMaterial(std::string_view nameView) {
    // An empty name selects the material "": Blender writes `newmtl ` and `usemtl ` for an
    // unnamed material.
    material_ = materialIndex(std::string(nameView), false);
  }

  // The index of material `name` in Scene::materials, added on first use. The default material
  // has its own slot, so a library material called the same is not confused with it.
  std::uint32_t materialIndex(const std::string& name, bool isDefault) {
    auto& slot = isDefault ? defaultMaterial_ : usedMaterial_[name];
    if (!slot) {
      slot = static_cast<std::uint32_t>(materials_.size());
      Material m;
      m.name = name;
      materials_.push_back(m);
      materialUse_.push_back({isDefault, where_.str()});
    }
    return *slot;
  }

  // Kd (times the map_Kd texture's mean, clamped) and Ke of every used material.
  void resolveMaterials(std::vector<std::string>& warnings) {
    std::string unknownNames, clampedNames, badTextures;
    std::size_t clamped = 0, textureFailures = 0, unknown = 0;
    // Lists in warnings stop after a few names, so a warning stays one readable line.
    constexpr std::size_t kNamesShown = 5;
    for (std::size_t i = 0; i < materials_.size(); ++i) {
      Material& m = materials_[i];
      if (materialUse_[i].isDefault) {
        m.reflectance = Rgb::grey(kDefaultReflectance);
        continue;
      }
      auto it = library_.find(m.name);
      if (it == library_.end()) {
        m.reflectance = Rgb::grey(kDefaultReflectance);
        if (unknown++ < kNamesShown)
          unknownNames += (unknownNames.empty() ? "" : ", ") + inQuotes(m.name) + " (first at " + materialUse_[i].first + ")";
        unknownMaterials_ += (unknownMaterials_.empty() ? "" : ", ") + inQuotes(m.name);
        continue;
      }
      const MtlEntry& e = it->second;
      m.emission = e.material.emission;
      Rgb rho = e.material.reflectance;
      if (!e.texture.empty()) {
        std::string why = "cannot open it";
        std::optional<Rgb> mean;
        if (auto in = openMtl_ ? openMtl_(e.texture) : nullptr; in && *in) mean = meanImageColour(*in, why);
        if (mean) {
          // Without Kd the texture alone gives the colour (Kd 1), as renderers read it.
          rho = (e.hasKd ? rho : Rgb::grey(1)) * *mean;
        } else if (textureFailures++ == 0) {
          badTextures = inQuotes(e.texture) + " (" + e.file + ":" + std::to_string(e.textureLine) + ": " + why + ")";
        }
      }
      if (rho.maxComponent() >= 1) {
        if (clamped++ < kNamesShown) clampedNames += (clampedNames.empty() ? "" : ", ") + inQuotes(m.name) + " (" + e.file + ":" + std::to_string(e.line) + ")";
        bool ignored = false;
        rho = clampedReflectance(rho, ignored);
      }
      m.reflectance = rho;
    }
    auto grey = [](double v) {
      std::ostringstream o;
      o << v;
      return o.str();
    };
    if (noMaterial_.count) {
      warnings.push_back(std::to_string(noMaterial_.count) + " face(s) have no usemtl before them, first at " + noMaterial_.first +
                         ": they get the default diffuse material " + inQuotes(kDefaultMaterialName) + " (reflectance " +
                         grey(kDefaultReflectance) + " grey, no emission)");
    }
    if (!unknownNames.empty()) {
      std::string known;
      std::size_t listed = 0;
      for (const auto& [k, entry] : library_)
        if (listed++ < 2 * kNamesShown) known += (known.empty() ? "" : ", ") + inQuotes(k);
      if (listed > 2 * kNamesShown) known += ", ... (" + std::to_string(listed) + " in all)";
      warnings.push_back("usemtl names " + std::to_string(unknown) + " material(s) no material library defines: " + unknownNames +
                         (unknown > kNamesShown ? ", ..." : "") + "; their faces get reflectance " +
                         grey(kDefaultReflectance) + " grey, no emission (" +
                         (known.empty() ? std::string("no material library was loaded") : "the libraries define " + known) + ")");
    }
    if (clamped) {
      warnings.push_back(std::to_string(clamped) + " material(s) have a reflectance channel >= 1 (Kd, times the map_Kd mean if any), " +
                         "clamped to " + grey(kMaxReflectance) + " so light is absorbed: " + clampedNames + (clamped > kNamesShown ? ", ..." : ""));
    }
    if (textureFailures) {
      warnings.push_back(std::to_string(textureFailures) + " map_Kd texture(s) could not be read, Kd used without them: first " +
                         badTextures);
    }
  }

  void loadLibrary(std::string_view name) {
    std::string lib(name);
    if (!loadedLibraries_.insert(lib).second) return;  // the same library named twice
    std::filesystem::path shown = std::filesystem::path(objName_).parent_path() / lib;
    std::unique_ptr<std::istream> in = openMtl_ ? openMtl_(lib) : nullptr;
    if (!in || !*in) {
      // Exporters sometimes name the library with another extension or after an old file
      // name; a .mtl of the same name beside the OBJ is then almost surely the one meant.
      std::vector<std::string> candidates;
      if (std::filesystem::path(lib).extension() != ".mtl") candidates.push_back(std::filesystem::path(lib).replace_extension(".mtl").string());
      candidates.push_back(std::filesystem::path(objName_).stem().string() + ".mtl");
      for (const std::string& other : candidates) {
        if (other == lib || loadedLibraries_.count(other)) continue;
        in = openMtl_ ? openMtl_(other) : nullptr;
        if (in && *in) {
          warnings_.push_back("material library " + inQuotes(lib) + " not found (" + where_.str() + "); read " + inQuotes(other) +
                              " beside the OBJ instead");
          loadedLibraries_.insert(other);
          shown = std::filesystem::path(objName_).parent_path() / other;
          break;
        }
      }
    }
    if (!in || !*in) {
      where_.fail("cannot open material library " + inQuotes(lib) + " (looked for " + shown.string() +
                  "); mtllib names are relative to the OBJ file's folder");
    }
    parseMtl(*in, shown.string(), library_);
  }

  Scene finish() {
    std::vector<std::string> warnings = std::move(warnings_);
    resolveMaterials(warnings);
    if (split_.count) {
      warnings.push_back(std::to_string(split_.count) +
                         " polygon(s) split into triangles (non-planar, non-convex or more than 4 sides), "
                         "first at " +
                         split_.first);
    }
    if (repeatedCorner_.count) {
      warnings.push_back(std::to_string(repeatedCorner_.count) +
                         " polygon(s) name a corner twice in a row (a zero-length edge); the repeat was dropped, first at " +
                         repeatedCorner_.first);
    }
    if (degenerate_.count) {
      warnings.push_back(std::to_string(degenerate_.count) +
                         " degenerate face(s) skipped (repeated vertices, collinear or zero area), first at " +
                         degenerate_.first);
    }
    if (untriangulated_.count) {
      warnings.push_back(std::to_string(untriangulated_.count) +
                         " polygon(s) skipped because they could not be triangulated (self-intersecting?), "
                         "first at " +
                         untriangulated_.first);
    }
    if (!unknown_.empty()) {
      std::string s = "ignored unsupported statements:";
      bool firstItem = true;
      for (const auto& [key, agg] : unknown_) {
        s += (firstItem ? " " : ", ") + key + " x" + std::to_string(agg.count) + " (first at " + agg.first + ")";
        firstItem = false;
      }
      warnings.push_back(s);
    }
    if (patches_.empty()) {
      std::string why = degenerate_.count || untriangulated_.count ? " (every face was degenerate and skipped)" : "";
      if (why.empty() && (unknown_.count("l") || unknown_.count("p"))) {
        why = " (it holds only points 'p' or lines 'l', which have no area)";
      }
      throw InputError(objName_, 0, "scene has no faces" + why + "; it needs 'f' statements with 3 or more vertices");
    }
    Scene scene;
    scene.name = std::filesystem::path(objName_).stem().string();
    scene.positions = vertices_.takeScenePositions();
    scene.patches = std::move(patches_);
    scene.materials = std::move(materials_);
    scene.cameras = std::move(cameras_);
    scene.unit = unit_;
    scene.warnings = std::move(warnings);
    moveNearOrigin(scene);  // every computation runs near the origin; writers add Scene::origin back
    applyLighting(scene, lighting_, objName_);
    if (!isLit(scene)) {
      throw InputError(
          objName_, 0,
          "scene has no emitter: no face uses a material with positive Ke (emitted radiance)" +
              (unknownMaterials_.empty() ? std::string()
                                         : " (no material library defines " + unknownMaterials_ + ", used by some faces)") +
              (noMaterial_.count ? " (" + std::to_string(noMaterial_.count) + " face(s) have no usemtl)" : std::string()) + "; " +
              howToLight());
    }
    return scene;
  }

  std::string objName_;
  const MtlOpener& openMtl_;
  const SceneLighting& lighting_;
  Where where_{};

  VertexSharing vertices_;  // the OBJ's vertices and the scene positions made from them
  std::size_t texCoordCount_ = 0, normalCount_ = 0;

  std::map<std::string, MtlEntry> library_;
  std::set<std::string> loadedLibraries_;
  std::map<std::string, std::optional<std::uint32_t>> usedMaterial_;
  std::optional<std::uint32_t> defaultMaterial_;
  std::optional<std::uint32_t> material_;  // selected by the last usemtl
  std::uint32_t faceMaterial_ = 0;         // the material of the face being read
  struct MaterialUse {
    bool isDefault;
    std::string first;  // file:line of its first use
  };
  std::vector<MaterialUse> materialUse_;  // parallel to materials_
  std::vector<std::string> warnings_;     // warnings raised while reading (before finish)
  bool encodingChecked_ = false;          // the first non-empty line has been looked at
  std::string unknownMaterials_;          // quoted usemtl names no library defines, for the no-emitter error

  std::vector<Patch> patches_;
  std::vector<Material> materials_;
  std::vector<Camera> cameras_;
  std::optional<LengthUnit> unit_;

  Aggregate split_, degenerate_, untriangulated_, noMaterial_, repeatedCorner_;
  std::map<std::string, Aggregate> unknown_;
};

}  // namespace

Scene parseObj(std::istream& obj, const std::string& objName, const MtlOpener& openMtl, const SceneLighting& lighting) {
  ObjParser parser(objName, openMtl, lighting);
  return parser.parse(obj);
}

Scene readObj(const std::filesystem::path& path, const SceneLighting& lighting) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path.string(), 0, "cannot open scene file: no such file");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(), 0, "cannot open scene file: not a regular file (a Wavefront .obj is expected)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot open scene file: it exists but cannot be read");
  const std::filesystem::path folder = path.parent_path();
  MtlOpener opener = [folder](const std::string& name) -> std::unique_ptr<std::istream> {
    std::filesystem::path p = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : folder / name;
    std::error_code e;
    if (!std::filesystem::is_regular_file(p, e)) return nullptr;
    auto file = std::make_unique<std::ifstream>(p, std::ios::binary);
    if (!*file) return nullptr;
    return file;
  };
  return parseObj(in, path.string(), opener, lighting);
}

}  // namespace radmesh
