// Tests for the OBJ/MTL reader: every error path, index forms, sharing rule, splits and warnings.
#include "scene/obj_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <unistd.h>

#include "core/error.h"
#include "core/random.h"

namespace radmesh {
namespace {

using Files = std::map<std::string, std::string>;

// A light-grey and an emitting material, enough for most tests.
const char* kMtl =
    "# test materials\n"
    "newmtl white\n"
    "Kd 0.5 0.5 0.5\n"
    "newmtl light\n"
    "Kd 0 0 0\n"
    "Ke 1 2 3\n";

MtlOpener openerFor(Files files) {
  return [files](const std::string& name) -> std::unique_ptr<std::istream> {
    auto it = files.find(name);
    if (it == files.end()) return nullptr;
    return std::make_unique<std::istringstream>(it->second);
  };
}

Scene parse(const std::string& obj, Files mtl = {{"m.mtl", kMtl}}) {
  std::istringstream in(obj);
  return parseObj(in, "m.obj", openerFor(std::move(mtl)));
}

// Returns the InputError message (and line), failing the test if parsing succeeds.
struct Failure {
  std::string message;
  std::size_t line = 0;
};
Failure failure(const std::string& obj, Files mtl = {{"m.mtl", kMtl}}) {
  try {
    parse(obj, std::move(mtl));
  } catch (const InputError& e) {
    return {e.what(), e.line()};
  }
  ADD_FAILURE() << "expected an InputError for:\n" << obj;
  return {};
}

// Header shared by the small scenes below: library on line 1, a lit unit square on lines 2-7.
const std::string kLitSquare =
    "mtllib m.mtl\n"  // 1
    "v 0 0 0\n"       // 2
    "v 1 0 0\n"       // 3
    "v 1 1 0\n"       // 4
    "v 0 1 0\n"       // 5
    "usemtl light\n"  // 6
    "f 1 2 3 4\n";    // 7

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

// --- basic geometry ------------------------------------------------------------------------

TEST(ObjReader, TriangleAreaAndNormalFollowRightHandRule) {
  Scene s = parse("mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 0 3 0\nusemtl light\nf 1 2 3\nf 1 3 2\n");
  ASSERT_EQ(s.patches.size(), 2u);
  EXPECT_EQ(s.patches[0].cornerCount, 3);
  EXPECT_DOUBLE_EQ(s.patches[0].area, 3.0);  // ½ · 2 · 3
  EXPECT_NEAR((s.patches[0].normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_NEAR((s.patches[1].normal - Vec3(0, 0, -1)).norm(), 0, 1e-15);
  EXPECT_EQ(s.patches[0].sourceLine, 6u);
  EXPECT_EQ(s.patches[1].sourceLine, 7u);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjReader, PlanarConvexQuadStaysOnePatch) {
  Scene s = parse("mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 0 -1\nv 0 0 -1\nusemtl light\nf 1 2 3 4\n");
  ASSERT_EQ(s.patches.size(), 1u);
  const Patch& p = s.patches[0];
  EXPECT_EQ(p.cornerCount, 4);
  EXPECT_DOUBLE_EQ(p.area, 2.0);
  // (2,0,0) × (0,0,-1) points along +y.
  EXPECT_NEAR((p.normal - Vec3(0, 1, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(s.corner(p, 2), Vec3(2, 0, -1));
  EXPECT_DOUBLE_EQ(s.totalArea(), 2.0);
}

TEST(ObjReader, MaterialsHoldReflectanceAndPiTimesKe) {
  Scene s = parse(kLitSquare + "usemtl white\nf 4 3 2 1\n");
  ASSERT_EQ(s.materials.size(), 2u);  // only used materials, in order of first use
  EXPECT_EQ(s.materials[0].name, "light");
  EXPECT_EQ(s.materials[1].name, "white");
  EXPECT_DOUBLE_EQ(s.materials[0].emission.r, std::numbers::pi * 1);
  EXPECT_DOUBLE_EQ(s.materials[0].emission.g, std::numbers::pi * 2);
  EXPECT_DOUBLE_EQ(s.materials[0].emission.b, std::numbers::pi * 3);
  EXPECT_EQ(s.materials[1].reflectance, Rgb::grey(0.5));
  EXPECT_FALSE(s.materials[1].isEmitter());
  EXPECT_EQ(s.patches[1].material, 1u);
  // Strongest emitter: the unit-area light's blue channel, π·3·1.
  EXPECT_DOUBLE_EQ(s.strongestEmitterPower(), 3 * std::numbers::pi);
  EXPECT_EQ(s.name, "m");
}

TEST(ObjReader, StrongestEmitterPowerIsMaxOverPatchesOfMaxChannel) {
  // A 2×1 patch of Ke (1,2,3) → max channel 3π·2; a unit patch of Ke 5 grey → 5π.
  Files mtl{{"m.mtl", std::string(kMtl) + "newmtl bright\nKe 5\n"}};
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "usemtl light\nf 1 2 3 4\nusemtl bright\nf 5 6 7 8\n",
      mtl);
  EXPECT_DOUBLE_EQ(s.strongestEmitterPower(), 6 * std::numbers::pi);
  EXPECT_EQ(s.materials[1].emission, Rgb::grey(5 * std::numbers::pi));
  EXPECT_EQ(s.materials[1].reflectance, Rgb());  // no Kd: black
  EXPECT_DOUBLE_EQ(s.totalArea(), 3.0);
}

// --- syntax --------------------------------------------------------------------------------

TEST(ObjReader, AllFaceIndexFormsGiveTheSamePatch) {
  const std::string head = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1 0\nvn 0 0 1\nusemtl light\n";
  for (const char* f : {"f 1 2 3", "f 1/1 2/2 3/3", "f 1//1 2//1 3//1", "f 1/1/1 2/2/1 3/3/1", "f 1 2/2 3//1"}) {
    Scene s = parse(head + f + "\n");
    ASSERT_EQ(s.patches.size(), 1u) << f;
    EXPECT_DOUBLE_EQ(s.patches[0].area, 0.5) << f;
    EXPECT_EQ(s.corner(s.patches[0], 1), Vec3(1, 0, 0)) << f;
  }
}

TEST(ObjReader, NegativeIndicesCountBackFromTheLastVertex) {
  // -1 is the most recent vertex at the point of the face, not at the end of the file.
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl light\nf -4 -3 -2 -1\n"
      "v 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n");
  ASSERT_EQ(s.patches.size(), 2u);
  EXPECT_EQ(s.corner(s.patches[0], 0), Vec3(0, 0, 0));
  EXPECT_EQ(s.corner(s.patches[0], 3), Vec3(0, 1, 0));
  EXPECT_EQ(s.corner(s.patches[1], 0), Vec3(5, 5, 5));
  EXPECT_EQ(s.corner(s.patches[1], 2), Vec3(5, 6, 5));
}

TEST(ObjReader, CrlfBlankLinesTabsCommentsAndIgnoredStatements) {
  Scene s = parse(
      "# a comment\r\n"
      "mtllib m.mtl   \r\n"
      "\r\n"
      "o thing\r\n"
      "g group1 group2\r\n"
      "s 1\r\n"
      "v\t0 0 0  \r\n"
      "v +1 0 0 # trailing comment\r\n"
      "v 1 1.0e0 0\r\n"
      "v 0 1 0 0.5 0.5 0.5\r\n"  // vertex colour, ignored
      "s off\r\n"
      "usemtl light\t\r\n"
      "f 1 2 3 4\r\n");
  ASSERT_EQ(s.patches.size(), 1u);
  EXPECT_EQ(s.patches[0].cornerCount, 4);
  EXPECT_DOUBLE_EQ(s.patches[0].area, 1.0);
  EXPECT_EQ(s.patches[0].sourceLine, 13u);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjReader, UnknownStatementsGiveOneAggregatedWarning) {
  Scene s = parse(kLitSquare + "l 1 2\nvp 0.5\nl 2 3\ncstype bezier\n");
  ASSERT_EQ(s.warnings.size(), 1u);
  const std::string& w = s.warnings[0];
  EXPECT_HAS(w, "l x2 (first at m.obj:8)");
  EXPECT_HAS(w, "vp x1 (first at m.obj:9)");
  EXPECT_HAS(w, "cstype x1");
}

TEST(ObjReader, SeveralLibrariesInOneMtllib) {
  Files mtl{{"a.mtl", "newmtl a\nKd 0.1 0.2 0.3\n"}, {"b.mtl", "newmtl b\nKe 1\n"}};
  Scene s = parse("mtllib a.mtl b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl b\nf 1 2 3\nusemtl a\nf 1 3 2\n", mtl);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].reflectance, Rgb(0.1, 0.2, 0.3));
}

TEST(ObjReader, MtlToleratesOtherKeysCrlfAndGreyKd) {
  Files mtl{{"m.mtl",
             "newmtl light\r\nKa 1 1 1\r\nKs 0.9 0.9 0.9\r\nNs 10\r\nillum 2\r\nmap_Kd tex.png\r\n"
             "Kd 0.25\r\nKe 0 0 1\r\n"}};
  Scene s = parse("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1 2 3\n", mtl);
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.25));
  EXPECT_EQ(s.materials[0].emission, Rgb(0, 0, std::numbers::pi));
}

TEST(ObjReader, CameraComment) {
  Scene s = parse("# radmesh camera 1 2 3 0 0 2 0 1 0 45\n" + kLitSquare);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(s.cameras[0].direction, Vec3(0, 0, 1));  // normalised from (0,0,2)
  EXPECT_EQ(s.cameras[0].up, Vec3(0, 1, 0));
  EXPECT_DOUBLE_EQ(s.cameras[0].verticalFovDegrees, 45);
  EXPECT_TRUE(parse(kLitSquare).cameras.empty());
  // Other radmesh-free comments are just comments.
  EXPECT_TRUE(parse("# camera 1 2\n# radmesh note\n" + kLitSquare).cameras.empty());
}

TEST(ObjReader, UnitsComment) {
  const Scene mm = parse("# radmesh units mm\n" + kLitSquare);
  ASSERT_TRUE(mm.unit.has_value());
  EXPECT_EQ(mm.unit->name, "mm");
  EXPECT_EQ(mm.unit->metres, 0.001);
  EXPECT_FALSE(parse(kLitSquare).unit.has_value()) << "a file that does not say has no unit";
  // The same unit twice is fine (a concatenated file); anything else is not a units line.
  EXPECT_EQ(parse("# radmesh units ft\n# radmesh units ft\n" + kLitSquare).unit->metres, 0.3048);
  EXPECT_FALSE(parse("# units mm\n# radmesh unit mm\n" + kLitSquare).unit.has_value());
}

TEST(ObjReader, UnderflowingNumberIsAcceptedAsTiny) {
  Scene s = parse("mtllib m.mtl\nv 1e-999 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1 2 3\n");
  EXPECT_LT(std::fabs(s.corner(s.patches[0], 0).x()), 1e-300);
}

// --- OBJ/MTL as exporters write it ------------------------------------------------------

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjReaderExporters, FacesWithoutUsemtlGetTheDefaultGreyWithOneWarning) {
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "f 1 2 3\nf 1 3 2\nusemtl light\nf 1 2 3\n");
  ASSERT_EQ(s.patches.size(), 3u);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "radmesh-default");
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.5));
  EXPECT_FALSE(s.materials[0].isEmitter());
  EXPECT_EQ(s.patches[1].material, 0u);
  EXPECT_EQ(s.patches[2].material, 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "2 face(s) have no usemtl");
  EXPECT_HAS(s.warnings[0], "first at m.obj:5");
  EXPECT_HAS(s.warnings[0], "reflectance 0.5 grey");
}

TEST(ObjReaderExporters, UnknownUsemtlNamesGetTheDefaultGreyInOneWarning) {
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "usemtl Default\nf 1 2 3\nusemtl chalk\nf 1 3 2\nusemtl Default\nf 1 3 2\n" +
                  "usemtl light\nf 1 2 3\n");
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].name, "Default");  // the name is kept, e.g. for --emission
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.5));
  EXPECT_EQ(s.materials[1].reflectance, Rgb::grey(0.5));
  EXPECT_EQ(s.patches[2].material, 0u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "usemtl names 2 material(s) no material library defines");
  EXPECT_HAS(s.warnings[0], "'Default' (first at m.obj:5), 'chalk' (first at m.obj:7)");
  EXPECT_HAS(s.warnings[0], "'light', 'white'");
  // Many unknown names: counted, the first five named, so the warning stays one short line.
  std::string many = "mtllib m.mtl\n" + kTriangle;
  for (int i = 1; i <= 7; ++i) many += "usemtl u" + std::to_string(i) + "\nf 1 2 3\n";
  Scene u = parse(many + "usemtl light\nf 1 3 2\n");
  ASSERT_EQ(u.warnings.size(), 1u);
  EXPECT_HAS(u.warnings[0], "usemtl names 7 material(s)");
  EXPECT_HAS(u.warnings[0], "'u5' (first at m.obj:13), ...;");
  EXPECT_EQ(u.warnings[0].find("'u6'"), std::string::npos) << u.warnings[0];
  // Without any library the warning says so.
  Scene t = parse(kTriangle + "usemtl Default\nf 1 2 3\n" + "mtllib m.mtl\nusemtl light\nf 1 3 2\n",
                  {{"m.mtl", "newmtl light\nKe 1\n"}});
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_HAS(t.warnings[0], "'Default' (first at m.obj:4)");
}

TEST(ObjReaderExporters, UsemtlBeforeItsMtllibStillFindsTheMaterial) {
  // Some exporters write mtllib after the first group (cube_mtllib_after_g.obj).
  Scene s = parse(kTriangle + "g cube\nusemtl light\nmtllib m.mtl\nf 1 2 3\n");
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_TRUE(s.materials[0].isEmitter());
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjReaderExporters, ReflectanceAtLeastOneIsClampedWithOneWarning) {
  Files mtl{{"m.mtl", "newmtl a\nKd 1 0.5 0.97\nKe 1\nnewmtl b\nKd 7\nnewmtl unused\nKd 2\n"}};
  Scene s = parse(kTriangle + "mtllib m.mtl\nusemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n", mtl);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].reflectance, Rgb(0.95, 0.5, 0.97));  // only channels >= 1 change
  EXPECT_EQ(s.materials[1].reflectance, Rgb::grey(0.95));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "2 material(s) have a reflectance channel >= 1");
  EXPECT_HAS(s.warnings[0], "clamped to 0.95");
  EXPECT_HAS(s.warnings[0], "'a' (m.mtl:1), 'b' (m.mtl:4)");
}

TEST(ObjReaderExporters, BlenderUnnamedMaterial) {
  // Blender 2.6 writes `newmtl ` and `usemtl ` for a material without a name (empty_mat.obj).
  Files mtl{{"m.mtl", "newmtl \nKd 0.8 0.8 0.8\nKe 1\n"}};
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "usemtl \nf 1 2 3\n", mtl);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "");
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.8));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjReaderExporters, IgnoredMtlKeysGiveNoWarning) {
  Files mtl{{"m.mtl",
             "newmtl light\nKa 0.2 0.2 0.2\nKs 0.9 0.9 0.9\nNs 400\nNi 1.5\nd 0.5\nTr 0.5\nillum 2\nTf 1 1 1\n"
             "map_Ks spec.png\nmap_Bump -bm 2 bump.png\nbump b.png\nmap_d a.png\nKd 0.3\nKe 1\n"}};
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "usemtl light\nf 1 2 3\n", mtl);
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.3));
  EXPECT_TRUE(s.warnings.empty());
}

// An uncompressed 24-bit TGA of w×1 pixels given as (r, g, b) bytes.
std::string tga(const std::vector<std::array<unsigned char, 3>>& pixels) {
  std::string t(18, '\0');
  t[2] = 2;  // uncompressed true-colour
  t[12] = static_cast<char>(pixels.size());
  t[14] = 1;
  t[16] = 24;
  for (const auto& p : pixels) t += {static_cast<char>(p[2]), static_cast<char>(p[1]), static_cast<char>(p[0])};  // BGR
  return t;
}

TEST(ObjReaderExporters, MapKdMultipliesKdByTheTexturesLinearMean) {
  // Black and white average to 0.5 in linear light; sRGB 128 decodes to ((128/255 + 0.055) /
  // 1.055)^2.4 = 0.21586. Without Kd the texture alone gives ρ, and a red channel of 1 is
  // clamped like Kd 1 is.
  const double srgb128 = std::pow((128 / 255.0 + 0.055) / 1.055, 2.4);
  Files files{{"m.mtl", "newmtl a\nKd 0.8 0.8 0.8\nKe 1\nmap_Kd -s 1 1 1 .\\tex\\bw.tga\nnewmtl b\nmap_Kd c.tga\n"},
              {"tex/bw.tga", tga({{255, 255, 255}, {0, 0, 0}})},
              {"c.tga", tga({{255, 0, 128}})}};
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n", files);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_NEAR(s.materials[0].reflectance.r, 0.4, 1e-15);
  EXPECT_NEAR(s.materials[0].reflectance.b, 0.4, 1e-15);
  EXPECT_EQ(s.materials[1].reflectance.r, 0.95);
  EXPECT_EQ(s.materials[1].reflectance.g, 0);
  EXPECT_NEAR(s.materials[1].reflectance.b, srgb128, 1e-15);
  ASSERT_EQ(s.warnings.size(), 1u);  // the clamp
  EXPECT_HAS(s.warnings[0], "'b'");
}

TEST(ObjReaderExporters, ABlenderExportReadsWithoutAWarning) {
  // What Blender 3.4's OBJ exporter writes (issue 11): CRLF line ends, `o` objects, vertex
  // texture coordinates and normals, `s 0` / `s 1` smoothing groups, its MTL with every
  // Principled-BSDF key (Ns Ka Ks Ni d illum), Kd 0.8, a lamp material whose Ke makes it emit,
  // and a map_Kd texture. Nothing here is wrong, so a user must see no warning at all.
  const std::string mtl =
      "# Blender 3.4.1 MTL File: 'room.blend'\r\n# www.blender.org\r\n\r\n"
      "newmtl Floor\r\nNs 250.000000\r\nKa 1.000000 1.000000 1.000000\r\nKd 0.800000 0.800000 0.800000\r\n"
      "Ks 0.500000 0.500000 0.500000\r\nKe 0.000000 0.000000 0.000000\r\nNi 1.450000\r\nd 1.000000\r\n"
      "illum 2\r\nmap_Kd textures/wood.tga\r\n\r\n"
      "newmtl Lamp\r\nNs 250.000000\r\nKa 1.000000 1.000000 1.000000\r\nKd 0.800000 0.800000 0.800000\r\n"
      "Ks 0.500000 0.500000 0.500000\r\nKe 10.000000 10.000000 10.000000\r\nNi 1.450000\r\nd 1.000000\r\n"
      "illum 2\r\n";
  const std::string obj =
      "# Blender 3.4.1\r\n# www.blender.org\r\nmtllib room.mtl\r\n"
      "o Floor\r\nv -1.000000 0.000000 1.000000\r\nv 1.000000 0.000000 1.000000\r\n"
      "v 1.000000 0.000000 -1.000000\r\nv -1.000000 0.000000 -1.000000\r\n"
      "vn -0.0000 1.0000 -0.0000\r\nvt 0.000000 0.000000\r\nvt 1.000000 0.000000\r\nvt 1.000000 1.000000\r\n"
      "vt 0.000000 1.000000\r\ns 0\r\nusemtl Floor\r\nf 1/1/1 2/2/1 3/3/1 4/4/1\r\n"
      "o Lamp\r\nv -0.250000 1.900000 -0.250000\r\nv 0.250000 1.900000 -0.250000\r\n"
      "v 0.250000 1.900000 0.250000\r\nv -0.250000 1.900000 0.250000\r\n"
      "vn -0.0000 -1.0000 -0.0000\r\nvt 0.000000 0.000000\r\nvt 1.000000 0.000000\r\nvt 1.000000 1.000000\r\n"
      "vt 0.000000 1.000000\r\ns 1\r\nusemtl Lamp\r\nf 5/5/2 6/6/2 7/7/2 8/8/2\r\n";
  // A 2-texel wood texture: sRGB (200, 150, 100) and (100, 50, 0).
  Files files{{"room.mtl", mtl}, {"textures/wood.tga", tga({{200, 150, 100}, {100, 50, 0}})}};
  const Scene s = parse(obj, files);
  EXPECT_TRUE(s.warnings.empty()) << (s.warnings.empty() ? "" : s.warnings[0]);
  ASSERT_EQ(s.patches.size(), 2u);
  ASSERT_EQ(s.materials.size(), 2u);
  auto linear = [](double v8) { return std::pow((v8 / 255 + 0.055) / 1.055, 2.4); };
  EXPECT_NEAR(s.materials[0].reflectance.r, 0.8 * (linear(200) + linear(100)) / 2, 1e-12);  // Kd × the linear mean
  EXPECT_NEAR(s.materials[0].reflectance.b, 0.8 * (linear(100) + 0) / 2, 1e-12);
  EXPECT_FALSE(s.materials[0].isEmitter());
  EXPECT_EQ(s.materials[1].emission, Rgb::grey(10 * std::numbers::pi));  // E = π·Ke
  EXPECT_NEAR(s.patches[0].normal.y(), 1, 1e-12);                          // the floor faces up, the lamp down
  EXPECT_NEAR(s.patches[1].normal.y(), -1, 1e-12);
}

TEST(ObjReaderExporters, MissingOrBrokenTexturesAreOneWarning) {
  Files files{{"m.mtl", "newmtl a\nKd 0.5\nKe 1\nmap_Kd gone.png\nnewmtl b\nKd 0.25\nmap_Kd junk.png\n"},
              {"junk.png", "not an image at all"}};
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n", files);
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.5));  // Kd alone
  EXPECT_EQ(s.materials[1].reflectance, Rgb::grey(0.25));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "2 map_Kd texture(s) could not be read");
  EXPECT_HAS(s.warnings[0], "'gone.png' (m.mtl:4: cannot open it)");
}

TEST(ObjReaderExporters, MissingMtllibFallsBackToTheSameNamedMtlWithAWarning) {
  Files mtl{{"m.mtl", kMtl}};
  Scene s = parse("mtllib m.mat\n" + kTriangle + "usemtl light\nf 1 2 3\n", mtl);
  EXPECT_TRUE(s.materials[0].isEmitter());
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "material library 'm.mat' not found (m.obj:1); read 'm.mtl'");
  // The library named after the OBJ is also found when the mtllib name is another one.
  Scene t = parse("mtllib old_name.mtl\n" + kTriangle + "usemtl light\nf 1 2 3\n", mtl);
  EXPECT_HAS(t.warnings.at(0), "read 'm.mtl'");
}

// Counts the patches of s (all in the z = 0 plane) that contain (x, y) strictly.
int coverage(const Scene& s, double x, double y) {
  int n = 0;
  for (const Patch& p : s.patches) {
    bool inside = true;
    for (int k = 0; k < p.cornerCount; ++k) {
      const Vec3 &a = s.corner(p, k), &b = s.corner(p, (k + 1) % p.cornerCount);
      if ((b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x()) <= 0) inside = false;
    }
    n += inside;
  }
  return n;
}

TEST(ObjReaderTriangulation, KeyholePolygonWithBridgeEdgeCoversOutlineMinusHole) {
  // A 4×4 square with a 2×2 hole, joined by the bridge (0,0)-(1,1) walked both ways, as
  // LightWave writes holes (concave_polygon.obj): 10 corners, 2 of them repeated.
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 1 1 0\nv 1 3 0\nv 3 3 0\nv 3 1 0\nusemtl light\n"
      "f 1 2 3 4 1 5 6 7 8 5\n");
  ASSERT_EQ(s.patches.size(), 8u);  // n - 2 triangles of the 10-corner ring
  double area = 0;
  for (const Patch& p : s.patches) {
    area += p.area;
    EXPECT_NEAR((p.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  }
  EXPECT_NEAR(area, 12, 1e-12);
  // Exactly one triangle covers each point of the ring, none covers the hole or the outside
  // (grid points off every edge and diagonal of this polygon: quarter-integer offsets).
  for (double x = -0.375; x < 4.5; x += 0.25)
    for (double y = -0.3125; y < 4.5; y += 0.25) {
      const bool inOutline = x > 0 && x < 4 && y > 0 && y<4, inHole = x> 1 && x < 3 && y > 1 && y < 3;
      EXPECT_EQ(coverage(s, x, y), inOutline && !inHole ? 1 : 0) << x << ", " << y;
    }
  EXPECT_HAS(s.warnings.at(0), "split into triangles");
}

TEST(ObjReaderTriangulation, RandomStarShapedPolygonsAreCoveredOnce) {
  // Star-shaped polygons (random radius per corner at increasing angles) are simple and
  // mostly concave. The triangles must tile them: areas sum to the shoelace area and every
  // sample point inside is covered once, outside not at all.
  for (std::uint64_t trial = 0; trial < 40; ++trial) {
    RandomStream rng(11, trial);
    const int n = 5 + static_cast<int>(rng.uniform() * 40);
    std::string obj = "mtllib m.mtl\n";
    std::vector<Vec2> ring;
    for (int i = 0; i < n; ++i) {
      const double angle = 2 * std::numbers::pi * (i + 0.8 * rng.uniform()) / n, r = 0.2 + rng.uniform();
      ring.emplace_back(r * std::cos(angle), r * std::sin(angle));
      obj += "v " + std::to_string(ring.back().x()) + " " + std::to_string(ring.back().y()) + " 0\n";
    }
    // Read back the printed (rounded) coordinates so the reference uses the same points.
    std::istringstream back(obj);
    std::string word;
    ring.clear();
    while (back >> word)
      if (word == "v") {
        double x, y, z;
        back >> x >> y >> z;
        ring.emplace_back(x, y);
      }
    obj += "usemtl light\nf";
    for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i);
    Scene s = parse(obj + "\n");
    double shoelace = 0;
    for (int i = 0; i < n; ++i) shoelace += ring[i].x() * ring[(i + 1) % n].y() - ring[(i + 1) % n].x() * ring[i].y();
    shoelace /= 2;
    double area = 0;
    for (const Patch& p : s.patches) area += p.area;
    // Rounding: each triangle's area is exact to a few ulps of the polygon's (area <= 4).
    EXPECT_NEAR(area, shoelace, 1e-12) << "trial " << trial;
    for (int k = 0; k < 200; ++k) {
      const double x = 2.4 * rng.uniform() - 1.2, y = 2.4 * rng.uniform() - 1.2;
      int winding = 0;  // crossing number of the ring
      for (int i = 0; i < n; ++i) {
        const Vec2 &a = ring[i], &b = ring[(i + 1) % n];
        if ((a.y() > y) != (b.y() > y) && x < a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) winding ^= 1;
      }
      EXPECT_EQ(coverage(s, x, y), winding) << "trial " << trial << " at " << x << ", " << y;
    }
  }
}

TEST(ObjReaderTriangulation, ConsecutiveRepeatedCornersAreDropped) {
  Scene s = parse("mtllib m.mtl\n" + kTriangle + "v 1 0 0\nusemtl light\nf 1 2 4 3 1\n");
  ASSERT_EQ(s.patches.size(), 1u);
  EXPECT_EQ(s.patches[0].cornerCount, 3);
  EXPECT_DOUBLE_EQ(s.patches[0].area, 0.5);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "1 polygon(s) name a corner twice in a row");
}

TEST(ObjReaderErrors, Utf16AndUtf32AreRefusedSayingSo) {
  auto encoded = [](const std::string& ascii, int width, bool bigEndian, bool bom) {
    std::string out;
    auto put = [&](char32_t c) {
      for (int i = 0; i < width; ++i) {
        const int shift = 8 * (bigEndian ? width - 1 - i : i);
        out.push_back(static_cast<char>((c >> shift) & 0xFF));
      }
    };
    if (bom) put(0xFEFF);
    for (char c : ascii) put(static_cast<unsigned char>(c));
    return out;
  };
  const std::string text = "mtllib m.mtl\n" + kTriangle + "usemtl light\nf 1 2 3\n";
  for (bool be : {false, true})
    for (bool bom : {false, true}) {
      Failure f16 = failure(encoded(text, 2, be, bom));
      EXPECT_HAS(f16.message, "m.obj:1: the file is UTF-16 encoded text");
      EXPECT_HAS(failure(encoded(text, 4, be, bom)).message, "the file is UTF-32 encoded text");
      EXPECT_HAS(failure(encoded("# comment\n" + text, 2, be, bom)).message, "UTF-16");
    }
  // UTF-8, with or without the byte-order mark Windows tools write, is what OBJ files are.
  EXPECT_EQ(parse("\xEF\xBB\xBF" + text).patches.size(), 1u);
  EXPECT_EQ(parse("\n\n" + text).patches.size(), 1u);
}

TEST(ObjReaderErrors, OnlyLinesAndPointsAreRefusedSayingSo) {
  Failure f = failure(kTriangle + "l 1 2 3\np 1\n");
  EXPECT_HAS(f.message, "no faces");
  EXPECT_HAS(f.message, "only points 'p' or lines 'l'");
}

// --- errors --------------------------------------------------------------------------------

TEST(ObjReaderErrors, UnreadableNumber) {
  Failure f = failure("mtllib m.mtl\nv 0 0 0\nv 1 abc 0\n");
  EXPECT_EQ(f.line, 3u);
  EXPECT_HAS(f.message, "m.obj:3:");
  EXPECT_HAS(f.message, "'abc'");
  EXPECT_HAS(f.message, "number");
  EXPECT_HAS(failure("v 1 2 3x\n").message, "'3x'");
  EXPECT_HAS(failure("vn 0 0 one\n").message, "m.obj:1:");
}

TEST(ObjReaderErrors, WrongNumberOfComponents) {
  Failure f = failure("v 1 2\n");
  EXPECT_HAS(f.message, "m.obj:1:");
  EXPECT_HAS(f.message, "3 coordinates");
  EXPECT_HAS(f.message, "got 2");
  EXPECT_HAS(failure("v 1 2 3 4\n").message, "got 4");
  EXPECT_HAS(failure("vn 1 2\n").message, "needs 3 numbers");
  EXPECT_HAS(failure("vt 1 2 3 4\n").message, "needs 1 to 3 numbers");
}

TEST(ObjReaderErrors, NonFiniteCoordinates) {
  EXPECT_HAS(failure("v nan 0 0\n").message, "not finite");
  EXPECT_HAS(failure("v 0 inf 0\n").message, "not finite");
  EXPECT_HAS(failure("v 0 0 -infinity\n").message, "not finite");
  Failure f = failure("\nv 0 0 1e999\n");
  EXPECT_HAS(f.message, "m.obj:2:");
  EXPECT_HAS(f.message, "overflows");
}

TEST(ObjReaderErrors, IndexOutOfRangeOrZero) {
  Failure f = failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1 2 4\n");
  EXPECT_HAS(f.message, "m.obj:6:");
  EXPECT_HAS(f.message, "out of range");
  EXPECT_HAS(f.message, "1..3");
  EXPECT_HAS(failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1 2 -4\n").message, "out of range");
  Failure z = failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 0 1 2\n");
  EXPECT_HAS(z.message, "m.obj:6:");
  EXPECT_HAS(z.message, "index 0 is not allowed");
  // Texture-coordinate and normal indices are checked too.
  EXPECT_HAS(failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1/1 2/1 3/1\n").message,
             "texture coordinate index 1 is out of range");
  EXPECT_HAS(failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1//2 2//1 3//1\n").message,
             "normal index 2 is out of range");
  EXPECT_HAS(failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1 2 x\n").message, "'x'");
}

TEST(ObjReaderErrors, BadFaceVertexForm) {
  const std::string head = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nusemtl light\n";
  for (const char* f : {"f 1/1/1/1 2 3", "f 1/ 2 3", "f /1 2 3", "f 1// 2 3", "f 1.5 2 3"}) {
    Failure e = failure(head + f + "\n");
    EXPECT_HAS(e.message, "m.obj:8:");
  }
  EXPECT_HAS(failure(head + "f 1/1/1/1 2 3\n").message, "allowed forms are v, v/vt, v//vn and v/vt/vn");
}

TEST(ObjReaderErrors, FaceBeforeVerticesAndTooFewCorners) {
  Failure f = failure("mtllib m.mtl\nusemtl light\nf 1 2 3\n");
  EXPECT_HAS(f.message, "m.obj:3:");
  EXPECT_HAS(f.message, "before any vertex");
  Failure g = failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nusemtl light\nf 1 2\n");
  EXPECT_HAS(g.message, "m.obj:5:");
  EXPECT_HAS(g.message, "at least 3");
}

TEST(ObjReaderErrors, UsemtlWithoutLibraryStillNeedsFacesToMatter) {
  // usemtl alone defines nothing; the file still has no faces.
  EXPECT_HAS(failure("mtllib m.mtl\nusemtl nope\n").message, "no faces");
}

TEST(ObjReaderErrors, MissingMaterialLibrary) {
  Failure f = failure("mtllib m.mtl other.mtl\n");
  EXPECT_HAS(f.message, "m.obj:1:");
  EXPECT_HAS(f.message, "cannot open material library 'other.mtl'");
  EXPECT_HAS(failure("mtllib\n").message, "at least one");
}

TEST(ObjReaderErrors, ReflectanceNegativeOrMalformed) {
  Failure f = failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nKd 0.5 -1 0.5\n"}});
  EXPECT_HAS(f.message, "m.mtl:2:");  // the MTL file and line, not the OBJ's
  EXPECT_HAS(f.message, "channel g = -1");
  EXPECT_HAS(f.message, "must be >= 0");
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nKd -0.1\n"}}).message, "channel r = -0.1");
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nKd 0.1 0.2\n"}}).message, "1 or 3 numbers");
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nKd 0.1 x 0.2\n"}}).message, "m.mtl:2:");
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nKd nan 0 0\n"}}).message, "not finite");
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nKd spectral x.spd\n"}}).message, "not supported");
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "map_Kd a.png\n"}}).message, "m.mtl:1: map_Kd before any newmtl");
}

TEST(ObjReaderErrors, NegativeEmission) {
  Failure f = failure("mtllib m.mtl\n", {{"m.mtl", "\nnewmtl a\nKe 1 -2 1\n"}});
  EXPECT_HAS(f.message, "m.mtl:3:");
  EXPECT_HAS(f.message, "negative");
  EXPECT_HAS(f.message, "Ke");
}

TEST(ObjReaderErrors, MtlStructure) {
  EXPECT_HAS(failure("mtllib m.mtl\n", {{"m.mtl", "Kd 0.5\n"}}).message, "m.mtl:1: Kd before any newmtl");
  Failure d = failure("mtllib m.mtl\n", {{"m.mtl", "newmtl a\nnewmtl a\n"}});
  EXPECT_HAS(d.message, "m.mtl:2:");
  EXPECT_HAS(d.message, "defined twice (first at m.mtl:1)");
}

TEST(ObjReaderErrors, SceneWithoutEmitter) {
  Failure f = failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n");
  EXPECT_EQ(f.line, 0u);
  EXPECT_EQ(f.message.rfind("m.obj: ", 0), 0u) << f.message;
  EXPECT_HAS(f.message, "no emitter");
  // An emitting material that is defined but unused does not light the scene.
  EXPECT_HAS(failure("mtllib m.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n").message, "no emitter");
}

TEST(ObjReaderErrors, NoEmitterMessageNamesBothWaysToLightTheScene) {
  const Failure f = failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n");
  EXPECT_HAS(f.message, "--emission NAME=R,G,B");
  EXPECT_HAS(f.message, "--sky R,G,B");
}

const char* kWhiteTriangle = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n";

SceneLighting emitting(std::vector<EmissionOverride> emission) {
  SceneLighting lighting;
  lighting.emission = std::move(emission);
  return lighting;
}

Scene parseLit(const std::string& obj, const SceneLighting& lighting) {
  std::istringstream in(obj);
  return parseObj(in, "m.obj", openerFor({{"m.mtl", kMtl}}), lighting);
}

TEST(ObjReaderLighting, EmissionOverrideMakesTheNamedMaterialEmitLikeKe) {
  const Scene scene = parseLit(kWhiteTriangle, emitting({{"white", {1, 2, 3}}}));
  ASSERT_EQ(scene.materials.size(), 1u);
  // As `Ke 1 2 3` would: E = π·Le; the reflectance is the file's.
  EXPECT_EQ(scene.materials[0].emission, Rgb(1, 2, 3) * std::numbers::pi);
  EXPECT_EQ(scene.materials[0].reflectance, Rgb::grey(0.5));
  // A zero override turns an emitter off: the scene is then unlit.
  const std::string lamp = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl light\nf 1 2 3\n";
  try {
    parseLit(lamp, emitting({{"light", {0, 0, 0}}}));
    ADD_FAILURE() << "an unlit scene was accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "no emitter");
  }
  // Faces without usemtl have the material "radmesh-default", which can be lit by that name.
  const Scene plain = parseLit("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", emitting({{"radmesh-default", {1, 1, 1}}}));
  EXPECT_TRUE(plain.materials[0].isEmitter());
}

TEST(ObjReaderLighting, UnknownMaterialNameIsAnErrorListingTheMaterials) {
  try {
    parseLit(kWhiteTriangle, emitting({{"Lamp", {1, 1, 1}}}));
    ADD_FAILURE() << "accepted an unknown material";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_HAS(m, "m.obj: --emission names material 'Lamp'");
    EXPECT_HAS(m, "the scene's materials are 'white'");
  }
  // Defined in the library but used by no face: it would light nothing, so it is refused too.
  EXPECT_THROW(parseLit(kWhiteTriangle, emitting({{"light", {1, 1, 1}}})), InputError);
}

TEST(ObjReaderLighting, BadValuesAndRepeatedNamesAreSettingErrors) {
  for (const Rgb bad : {Rgb(-1, 0, 0), Rgb(0, std::nan(""), 0), Rgb(0, 0, 2e20)}) {
    try {
      parseLit(kWhiteTriangle, emitting({{"white", bad}}));
      ADD_FAILURE() << "accepted a bad emission";
    } catch (const SettingError& e) {
      EXPECT_EQ(e.key(), "emission");
    }
  }
  EXPECT_THROW(parseLit(kWhiteTriangle, emitting({{"white", {1, 1, 1}}, {"white", {2, 2, 2}}})), SettingError);
}

TEST(ObjReaderErrors, SceneWithoutFaces) {
  Failure f = failure("mtllib m.mtl\nv 0 0 0\n");
  EXPECT_EQ(f.line, 0u);
  EXPECT_HAS(f.message, "no faces");
  Failure g = failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 2 0 0\nusemtl light\nf 1 2 3\n");
  EXPECT_HAS(g.message, "no faces");
  EXPECT_HAS(g.message, "degenerate");
  EXPECT_HAS(failure("").message, "no faces");
}

TEST(ObjReaderErrors, MalformedCamera) {
  Failure f = failure("# radmesh camera 1 2 3\n" + kLitSquare);
  EXPECT_HAS(f.message, "m.obj:1:");
  EXPECT_HAS(f.message, "10 numbers");
  EXPECT_HAS(failure("# radmesh camera 0 0 0 0 0 0 0 1 0 40\n").message, "direction is zero");
  EXPECT_HAS(failure("# radmesh camera 0 0 0 0 1 0 0 1 0 40\n").message, "parallel");
  EXPECT_HAS(failure("# radmesh camera 0 0 0 0 0 1 0 1 0 180\n").message, "(0, 180)");
}

TEST(ObjReaderErrors, MalformedUnits) {
  Failure unknown = failure("# radmesh units furlong\n" + kLitSquare);
  EXPECT_HAS(unknown.message, "m.obj:1:");
  EXPECT_HAS(unknown.message, "unknown unit 'furlong' (allowed: m, cm, mm, km, in, ft)");
  EXPECT_HAS(failure("# radmesh units\n" + kLitSquare).message, "needs one unit name");
  EXPECT_HAS(failure("# radmesh units mm m\n" + kLitSquare).message, "needs one unit name");
  Failure twice = failure("# radmesh units mm\n# radmesh units m\n" + kLitSquare);
  EXPECT_HAS(twice.message, "m.obj:2:");
  EXPECT_HAS(twice.message, "contradicts the earlier radmesh units mm");
}

TEST(ObjReaderErrors, ReadObjNamesMissingFile) {
  auto missing = std::filesystem::temp_directory_path() / "radmesh_scene_test_does_not_exist.obj";
  try {
    readObj(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), missing.string());
    EXPECT_HAS(std::string(e.what()), "no such file");
  }
  try {
    readObj(std::filesystem::temp_directory_path());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "not a regular file");
  }
}

// --- reading from disk -----------------------------------------------------------------------

// A fresh folder per test so parallel test runs do not collide.
class ObjReaderDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("radmesh_scene_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_ / "sub");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }
  std::filesystem::path dir_;
};

TEST_F(ObjReaderDisk, MtllibIsResolvedNextToTheObj) {
  write(dir_ / "sub" / "room.obj", "mtllib mats.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl lamp\nf 1 2 3\n");
  write(dir_ / "sub" / "mats.mtl", "newmtl lamp\nKe 2 2 2\n");
  Scene s = readObj(dir_ / "sub" / "room.obj");
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.materials[0].emission, Rgb::grey(2 * std::numbers::pi));
}

TEST_F(ObjReaderDisk, MissingMtlNamesItsPath) {
  write(dir_ / "sub" / "room.obj", "mtllib nowhere.mtl\n");
  try {
    readObj(dir_ / "sub" / "room.obj");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), (dir_ / "sub" / "room.obj").string() + ":1:");
    EXPECT_HAS(std::string(e.what()), (dir_ / "sub" / "nowhere.mtl").string());
  }
}

TEST_F(ObjReaderDisk, MtlErrorsNameTheMtlPath) {
  write(dir_ / "sub" / "room.obj", "mtllib mats.mtl\n");
  write(dir_ / "sub" / "mats.mtl", "newmtl lamp\nKd -2\n");
  try {
    readObj(dir_ / "sub" / "room.obj");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), (dir_ / "sub" / "mats.mtl").string() + ":2:");
  }
}

// --- vertex sharing rule -------------------------------------------------------------------

std::set<std::uint32_t> cornerSet(const Scene& s, const Patch& p) {
  return {p.corners.begin(), p.corners.begin() + p.cornerCount};
}
std::size_t sharedCorners(const Scene& s, const Patch& a, const Patch& b) {
  auto x = cornerSet(s, a), y = cornerSet(s, b);
  std::size_t n = 0;
  for (auto i : x) n += y.count(i);
  return n;
}

TEST(ObjReaderSharing, SameSurfaceSameMaterialShares) {
  // Two coplanar quads sharing the OBJ edge 2-3.
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
      "usemtl light\nf 1 2 3 4\nf 2 5 6 3\n");
  ASSERT_EQ(s.patches.size(), 2u);
  EXPECT_EQ(sharedCorners(s, s.patches[0], s.patches[1]), 2u);
  EXPECT_EQ(s.positions.size(), 6u);
}

TEST(ObjReaderSharing, DifferentMaterialsDoNotShare) {
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
      "usemtl light\nf 1 2 3 4\nusemtl white\nf 2 5 6 3\n");
  EXPECT_EQ(sharedCorners(s, s.patches[0], s.patches[1]), 0u);
  EXPECT_EQ(s.positions.size(), 8u);
  EXPECT_EQ(s.corner(s.patches[1], 0), Vec3(1, 0, 0));  // duplicated position, new index
}

TEST(ObjReaderSharing, CreaseDoesNotShareButGentleBendDoes) {
  // Second quad hinged on the edge x = 1, bent by angle a; normals then have dot cos a.
  // Threshold 0.999 ≈ cos 2.56°: 1° shares, 5° and 90° do not.
  auto bent = [](double degrees) {
    double a = degrees * std::numbers::pi / 180;
    std::ostringstream obj;
    obj.precision(17);
    obj << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
        << "v " << 1 + std::cos(a) << " 0 " << std::sin(a) << "\n"
        << "v " << 1 + std::cos(a) << " 1 " << std::sin(a) << "\n"
        << "usemtl light\nf 1 2 3 4\nf 2 5 6 3\n";
    Scene s = parse(obj.str());
    return sharedCorners(s, s.patches[0], s.patches[1]);
  };
  EXPECT_EQ(bent(1), 2u);
  EXPECT_EQ(bent(5), 0u);
  EXPECT_EQ(bent(90), 0u);
}

TEST(ObjReaderSharing, DistinctObjVerticesAtOnePositionAreNotMerged) {
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\n"
      "usemtl light\nf 1 2 3 4\nf 5 6 7 8\n");
  EXPECT_EQ(sharedCorners(s, s.patches[0], s.patches[1]), 0u);
}

TEST(ObjReaderSharing, ClosedCubeWithEightVerticesGetsTwentyFourCorners) {
  // Every cube corner is used by three faces with mutually perpendicular normals.
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 0 0 1\nv 1 0 1\nv 1 0 0\nv 0 1 0\nv 0 1 1\nv 1 1 1\nv 1 1 0\n"
      "usemtl light\nf 1 2 3 4\nf 1 5 6 2\nf 4 3 7 8\nf 1 4 8 5\nf 2 6 7 3\nf 5 8 7 6\n");
  EXPECT_EQ(s.patches.size(), 6u);
  EXPECT_EQ(s.positions.size(), 24u);
}

// --- splits and degenerate faces -----------------------------------------------------------

double triangleArea(const Scene& s, const Patch& p) {
  return 0.5 * (s.corner(p, 1) - s.corner(p, 0)).cross(s.corner(p, 2) - s.corner(p, 0)).norm();
}

TEST(ObjReaderSplit, NonPlanarQuadsBecomeTrianglesWithOneWarning) {
  // Unit square with one corner lifted by 0.01: its corners are ~0.0025 from the best-fit
  // plane, far above 1e-4 × diameter (√2·1e-4 ≈ 1.4e-4), so both quads are split.
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0.01\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1.01\nv 0 1 1\n"
      "usemtl light\nf 1 2 3 4\nf 5 6 7 8\n");
  ASSERT_EQ(s.patches.size(), 4u);
  for (const Patch& p : s.patches) {
    EXPECT_EQ(p.cornerCount, 3);
    EXPECT_NEAR(p.area, triangleArea(s, p), 1e-15);
    EXPECT_GT(p.normal.z(), 0.99);  // same side as the quad
  }
  // The two triangles of one quad share the diagonal: normals differ by ~0.8°, one surface.
  EXPECT_EQ(sharedCorners(s, s.patches[0], s.patches[1]), 2u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "2 polygon(s) split into triangles");
  EXPECT_HAS(s.warnings[0], "first at m.obj:11");
}

TEST(ObjReaderSplit, MeasuredCornellRedWallQuadIsSplit) {
  // FACTS.md: the measured red wall is non-planar by 3.2 mm over a ~780 mm diagonal, i.e. its
  // corners are ~0.8 mm ≈ 1e-3 × diameter from the best-fit plane, ten times the tolerance.
  Scene s = parse(
      "mtllib m.mtl\nv 552.8 0 0\nv 549.6 0 559.2\nv 556 548.8 559.2\nv 556 548.8 0\n"
      "usemtl light\nf 1 2 3 4\n");
  EXPECT_EQ(s.patches.size(), 2u);
  EXPECT_EQ(s.warnings.size(), 1u);
  // Cut along the shorter diagonal 1-3 (3.2 mm of x offset against 6.4 mm for 2-4).
  EXPECT_EQ(sharedCorners(s, s.patches[0], s.patches[1]), 2u);
  EXPECT_EQ(s.corner(s.patches[0], 0), Vec3(552.8, 0, 0));
  EXPECT_EQ(s.corner(s.patches[0], 2), Vec3(556, 548.8, 559.2));
}

TEST(ObjReaderSplit, QuadWithinPlanarityToleranceStaysAQuad) {
  // Lift 1e-6 ≪ 1e-4 × √2: planar for radmesh.
  Scene s = parse("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 1e-6\nv 0 1 0\nusemtl light\nf 1 2 3 4\n");
  ASSERT_EQ(s.patches.size(), 1u);
  EXPECT_EQ(s.patches[0].cornerCount, 4);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ObjReaderSplit, ConvexPentagonIsFanned) {
  // Unit square with a roof apex at (0.5, 1.5): area 1 + 0.25.
  Scene s = parse("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nusemtl light\nf 1 2 3 4 5\n");
  ASSERT_EQ(s.patches.size(), 3u);
  EXPECT_NEAR(s.totalArea(), 1.25, 1e-15);
  for (const Patch& p : s.patches) EXPECT_NEAR((p.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_EQ(s.warnings.size(), 1u);
}

TEST(ObjReaderSplit, ConcaveLShapeIsEarClipped) {
  // L of three unit squares: (0,0) (2,0) (2,1) (1,1) (1,2) (0,2); area 3, reflex corner (1,1).
  Scene s = parse(
      "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nusemtl light\n"
      "f 1 2 3 4 5 6\n");
  ASSERT_EQ(s.patches.size(), 4u);  // n − 2 triangles
  EXPECT_NEAR(s.totalArea(), 3.0, 1e-14);
  for (const Patch& p : s.patches) {
    EXPECT_NEAR((p.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);  // no flipped ear
    // Every triangle lies inside the L: its centroid is not in the missing square (1,2)×(1,2).
    Vec3 c = (s.corner(p, 0) + s.corner(p, 1) + s.corner(p, 2)) / 3;
    EXPECT_FALSE(c.x() > 1 && c.y() > 1) << c.transpose();
  }
}

TEST(ObjReaderSplit, ConcaveQuadIsCutThroughItsReflexCorner) {
  // Arrowhead (0,0) (2,1) (0,2) (0.5,1): reflex at (0.5,1); area = 2·½·|(2,1)×(0.5,1)| = 1.5.
  Scene s = parse("mtllib m.mtl\nv 0 0 0\nv 2 1 0\nv 0 2 0\nv 0.5 1 0\nusemtl light\nf 1 2 3 4\n");
  ASSERT_EQ(s.patches.size(), 2u);
  EXPECT_NEAR(s.totalArea(), 1.5, 1e-15);
  for (const Patch& p : s.patches) EXPECT_GT(p.normal.z(), 0);
}

TEST(ObjReaderSplit, DegenerateFacesAreSkippedWithOneWarning) {
  Scene s = parse(kLitSquare +
                  "v 2 0 0\n"     // 8 (index 5), collinear with 1 and 2
                  "f 1 2 2 3\n"   // 9: repeated vertex: the repeat is dropped, triangle 1 2 3 kept
                  "f 1 2 5\n"     // 10: collinear
                  "f 1 1 2\n"     // 11: repeated vertex leaving 2 corners: degenerate
                  "v 1 0 1e-9\n"  // 12 (index 6)
                  "f 1 2 6\n");   // 13: thin but real, kept
  // Face 13 has area ½·1·1e-9 = 5e-10 ≫ 1e-12 · diameter² = 1e-12, so it is not degenerate.
  ASSERT_EQ(s.patches.size(), 3u);
  EXPECT_EQ(s.patches[1].cornerCount, 3);
  EXPECT_EQ(s.patches[1].sourceLine, 9u);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_HAS(s.warnings[0], "2 polygon(s) name a corner twice in a row");
  EXPECT_HAS(s.warnings[0], "first at m.obj:9");
  EXPECT_HAS(s.warnings[1], "2 degenerate face(s) skipped");
  EXPECT_HAS(s.warnings[1], "first at m.obj:10");
}

TEST(ObjReaderSplit, NearlyCollinearBelowRelativeAreaIsDegenerate) {
  // Area ½ · 1 · 1e-13 = 5e-14 < 1e-12 · diameter² (diameter 1): skipped.
  Scene s = parse(kLitSquare + "v 0.5 1e-13 0\nf 1 2 5\n");
  EXPECT_EQ(s.patches.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_HAS(s.warnings[0], "1 degenerate face(s)");
}

// --- robustness ----------------------------------------------------------------------------

TEST(ObjReaderRobustness, MutatedInputEitherParsesOrThrowsInputError) {
  // Deterministic fuzzing: overwrite, insert or delete a few characters of a valid scene (and
  // of its MTL) and check that parsing never fails in any other way than InputError.
  const std::string obj = "# radmesh camera 0 0 -3 0 0 1 0 1 0 40\n" + kLitSquare +
                          "vt 0 0\nvn 0 0 1\nv 2 0 0\nv 2 1 0.5\nv 3 2 0\nusemtl white\n"
                          "f 2/1/1 5/1/1 6/1/1 3/1/1\nf -3 -2 -1 -4 -5\n";
  const std::string alphabet = "0123456789 -+./\n\r#eEfvnaxl";
  int parsed = 0, rejected = 0;
  for (std::uint64_t trial = 0; trial < 3000; ++trial) {
    RandomStream rng(7, trial);
    std::string o = obj, m = kMtl;
    std::string& target = trial % 4 == 0 ? m : o;
    int edits = 1 + static_cast<int>(rng.uniform() * 3);
    for (int e = 0; e < edits && !target.empty(); ++e) {
      auto at = static_cast<std::size_t>(rng.uniform() * static_cast<double>(target.size()));
      char c = alphabet[static_cast<std::size_t>(rng.uniform() * static_cast<double>(alphabet.size()))];
      double kind = rng.uniform();
      if (kind < 0.4)
        target[at] = c;
      else if (kind < 0.7)
        target.insert(target.begin() + static_cast<std::ptrdiff_t>(at), c);
      else
        target.erase(at, 1);
    }
    try {
      Scene s = parse(o, {{"m.mtl", m}});
      ++parsed;
      for (const Patch& p : s.patches) {
        ASSERT_TRUE(p.cornerCount == 3 || p.cornerCount == 4);
        for (int k = 0; k < p.cornerCount; ++k) ASSERT_LT(p.corners[k], s.positions.size());
        ASSERT_LT(p.material, s.materials.size());
        ASSERT_GT(p.area, 0);
        ASSERT_NEAR(p.normal.norm(), 1, 1e-12);
      }
    } catch (const InputError&) {
      ++rejected;
    }
  }
  // Both outcomes must occur, or the mutations are not exercising the parser.
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 100);
}

// --- range limits (regressions from test/catalogue: these inputs reached the PLY as NaN/inf) --

// A scene scaled by 1e40 is finite in double but its positions overflow the PLY's floats
// (max 3.4e38); Ke 1e300 overflowed the radiosity. Both are refused at their line, and the
// bounds themselves (1e15, 1e20, 1e-20) are accepted.
TEST(ObjReaderLimits, CoordinatesBeyondOneE15AreRefusedAtTheirLine) {
  const Failure f = failure("mtllib m.mtl\nv 0 0 0\nv 1e40 0 0\nv 0 1 0\nusemtl light\nf 1 2 3\n");
  EXPECT_EQ(f.line, 3u);
  EXPECT_HAS(f.message, "'1e40'");
  EXPECT_HAS(f.message, "1e15");
  EXPECT_EQ(failure("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 -1.5e15 0\nusemtl light\nf 1 2 3\n").line, 4u);
  EXPECT_EQ(parse("mtllib m.mtl\nv 0 0 0\nv 1e15 0 0\nv 0 -1e15 0\nusemtl light\nf 1 2 3\n").patches.size(), 1u);
}

TEST(ObjReaderLimits, EmissionOutsideOneEMinus20ToOneE20IsRefusedAtItsLine) {
  const std::string obj = "mtllib e.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl e\nf 1 2 3\n";
  for (const char* ke : {"Ke 1e300 1e300 1e300", "Ke 1 2e20 1", "Ke 1e-300", "Ke 4.9e-324"}) {
    const Failure f = failure(obj, {{"e.mtl", std::string("newmtl e\n") + ke + "\n"}});
    EXPECT_EQ(f.line, 2u) << ke;
    EXPECT_HAS(f.message, "Ke");
  }
  // The bounds, and a faint channel beside a normal one, are fine; Ke 0 is "no emission".
  for (const char* ke : {"Ke 1e20", "Ke 1e-20", "Ke 1 1e-30 0"}) {
    EXPECT_EQ(parse(obj, {{"e.mtl", std::string("newmtl e\n") + ke + "\n"}}).patches.size(), 1u) << ke;
  }
}

}  // namespace
}  // namespace radmesh
