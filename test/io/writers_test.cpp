// Tests of writePly / writeObj: files are read back by parsers written here from the format
// specs (not the writers' code) and compared value by value.
#include "io/writers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <locale>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "surface/polygon_fan.h"
#include "test_dir.h"

namespace radmesh {
namespace {

using test::readFile;
using test::ScratchDirectory;

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Independent reference formulas and parsers.

// sRGB curve from IEC 61966-2-1, written here again so colour checks do not reuse the code
// under test.
double referenceSrgb(double linear) {
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 1;
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}
int referenceByte(double radiosity, double exposure) {
  return static_cast<int>(std::floor(referenceSrgb(exposure * radiosity / kPi) * 255 + 0.5));
}

struct PlyProperty {
  std::string name;
  std::string type;       // scalar type, or the item type of a list
  std::string countType;  // empty unless a list
};
struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
  /// values[instance][property] holds one value (scalar) or the list items.
  std::vector<std::vector<std::vector<double>>> values;
};
struct PlyFile {
  std::vector<std::string> headerLines;
  std::vector<PlyElement> elements;
  const PlyElement& element(const std::string& name) const {
    for (const auto& e : elements)
      if (e.name == name) return e;
    throw std::runtime_error("no element " + name);
  }
};

std::size_t plyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  throw std::runtime_error("unknown PLY type " + type);
}

// Reads one little-endian value of the given PLY type, byte by byte (host-order independent).
double readPlyValue(const std::string& body, std::size_t& offset, const std::string& type) {
  const std::size_t size = plyTypeSize(type);
  if (offset + size > body.size()) throw std::runtime_error("PLY body ends early");
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < size; ++i) bits |= std::uint64_t{static_cast<unsigned char>(body[offset + i])} << (8 * i);
  offset += size;
  if (type == "float" || type == "float32") {
    const auto u = static_cast<std::uint32_t>(bits);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  if (type == "double" || type == "float64") {
    double d;
    std::memcpy(&d, &bits, 8);
    return d;
  }
  const bool isSigned = type == "char" || type == "short" || type == "int" || type.rfind("int", 0) == 0;
  if (isSigned && size < 8 && (bits >> (8 * size - 1)) != 0) return static_cast<double>(bits) - std::ldexp(1.0, 8 * size);
  return static_cast<double>(bits);
}

PlyFile parsePly(const std::string& bytes) {
  PlyFile ply;
  const std::string marker = "end_header\n";
  const std::size_t headerEnd = bytes.find(marker);
  if (headerEnd == std::string::npos) throw std::runtime_error("no end_header");
  std::istringstream header(bytes.substr(0, headerEnd + marker.size()));
  std::string line;
  while (std::getline(header, line)) {
    ply.headerLines.push_back(line);
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "element") {
      PlyElement e;
      words >> e.name >> e.count;
      ply.elements.push_back(e);
    } else if (keyword == "property") {
      if (ply.elements.empty()) throw std::runtime_error("property before element");
      PlyProperty p;
      words >> p.type;
      if (p.type == "list") words >> p.countType >> p.type;
      words >> p.name;
      ply.elements.back().properties.push_back(p);
    }
  }
  const std::string body = bytes.substr(headerEnd + marker.size());
  std::size_t offset = 0;
  for (auto& e : ply.elements) {
    e.values.resize(e.count);
    for (auto& instance : e.values) {
      for (const auto& p : e.properties) {
        std::vector<double> items;
        if (p.countType.empty()) {
          items.push_back(readPlyValue(body, offset, p.type));
        } else {
          const auto n = static_cast<std::size_t>(readPlyValue(body, offset, p.countType));
          for (std::size_t i = 0; i < n; ++i) items.push_back(readPlyValue(body, offset, p.type));
        }
        instance.push_back(std::move(items));
      }
    }
  }
  if (offset != body.size()) throw std::runtime_error("PLY body has " + std::to_string(body.size() - offset) + " trailing bytes");
  return ply;
}

struct ObjFile {
  std::vector<std::string> comments;
  std::vector<std::vector<double>> vertices;  // x y z r g b
  std::vector<std::vector<long>> faces;       // 1-based, as written
};

ObjFile parseObj(const std::string& text) {
  ObjFile obj;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      obj.comments.push_back(line);
      continue;
    }
    std::istringstream words(line);
    words.imbue(std::locale::classic());
    std::string keyword;
    words >> keyword;
    if (keyword == "v") {
      std::vector<double> v;
      double x;
      while (words >> x) v.push_back(x);
      if (!words.eof()) throw std::runtime_error("bad number in: " + line);
      obj.vertices.push_back(v);
    } else if (keyword == "f") {
      std::vector<long> f;
      long i;
      while (words >> i) f.push_back(i);
      if (!words.eof()) throw std::runtime_error("bad index in: " + line);
      obj.faces.push_back(f);
    } else {
      throw std::runtime_error("unexpected OBJ line: " + line);
    }
  }
  return obj;
}

// ---------------------------------------------------------------------------------------------
// Test meshes.

void addFace(ExportMesh& mesh, std::initializer_list<std::uint32_t> corners, const Rgb& radiosity) {
  mesh.faceVertices.insert(mesh.faceVertices.end(), corners);
  mesh.faceStart.push_back(static_cast<std::uint32_t>(mesh.faceVertices.size()));
  mesh.faceRadiosity.push_back(radiosity);
}

// Two quads and a triangle; positions with digits that float cannot hold exactly; radiosity
// values that exercise the toe, the power segment and clipping of the sRGB curve.
ExportMesh smallMesh() {
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {1.1, 0, 0}, {1.1, 2.2, 0}, {0, 2.2, 0}, {2.3, 0, -0.3}, {2.3, 2.2, 1e-7}};
  mesh.vertexRadiosity = {{0.0, 0.001, 0.5}, {1.0, 2.0, 0.25}, {0.3, 0.3, 0.3},
                          {0.01, 0.1, 0.9},  {5.0, 0.0, 0.0},  {0.7, 0.2, 0.05}};
  addFace(mesh, {0, 1, 2, 3}, {0.4, 0.5, 0.6});
  addFace(mesh, {1, 4, 5, 2}, {1.5, 0.002, 0.0});
  addFace(mesh, {3, 2, 5}, {0.0, 0.0, 0.123});
  return mesh;
}

// n×n grid of quads: enough data to cross the writers' 1 MiB chunk boundaries several times.
ExportMesh gridMesh(std::uint32_t n) {
  ExportMesh mesh;
  for (std::uint32_t j = 0; j <= n; ++j)
    for (std::uint32_t i = 0; i <= n; ++i) {
      mesh.positions.emplace_back(i * 0.37, j * 0.19, (i + j) % 7 * 0.01);
      mesh.vertexRadiosity.push_back(Rgb(i % 5 * 0.2, j % 3 * 0.3, (i * j) % 11 * 0.09));
    }
  for (std::uint32_t j = 0; j < n; ++j)
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t a = j * (n + 1) + i;
      addFace(mesh, {a, a + 1, a + n + 2, a + n + 1}, Rgb((i + j) % 13 * 0.07, 0.5, i % 2));
    }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// PLY

void expectPlyMatches(const PlyFile& ply, const ExportMesh& mesh, double exposure) {
  const PlyElement& vertex = ply.element("vertex");
  const PlyElement& face = ply.element("face");
  ASSERT_EQ(vertex.count, mesh.positions.size());
  ASSERT_EQ(face.count, mesh.faceCount());
  for (std::size_t v = 0; v < vertex.count; ++v) {
    const auto& value = vertex.values[v];
    const Vec3& p = mesh.positions[v];
    const Rgb& b = mesh.vertexRadiosity[v];
    // Floats are stored exactly, so equality with the float-rounded input is the right check.
    ASSERT_EQ(value[0][0], static_cast<float>(p.x()));
    ASSERT_EQ(value[1][0], static_cast<float>(p.y()));
    ASSERT_EQ(value[2][0], static_cast<float>(p.z()));
    ASSERT_EQ(value[3][0], referenceByte(b.r, exposure)) << "vertex " << v;
    ASSERT_EQ(value[4][0], referenceByte(b.g, exposure)) << "vertex " << v;
    ASSERT_EQ(value[5][0], referenceByte(b.b, exposure)) << "vertex " << v;
    ASSERT_EQ(value[6][0], static_cast<float>(b.r));
    ASSERT_EQ(value[7][0], static_cast<float>(b.g));
    ASSERT_EQ(value[8][0], static_cast<float>(b.b));
  }
  for (std::size_t f = 0; f < face.count; ++f) {
    const auto& value = face.values[f];
    const std::vector<double>& indices = value[0];
    ASSERT_EQ(indices.size(), mesh.faceStart[f + 1] - mesh.faceStart[f]);
    for (std::size_t i = 0; i < indices.size(); ++i) ASSERT_EQ(indices[i], mesh.faceVertices[mesh.faceStart[f] + i]);
    const Rgb& b = mesh.faceRadiosity[f];
    ASSERT_EQ(value[1][0], referenceByte(b.r, exposure)) << "face " << f;
    ASSERT_EQ(value[2][0], referenceByte(b.g, exposure)) << "face " << f;
    ASSERT_EQ(value[3][0], referenceByte(b.b, exposure)) << "face " << f;
    ASSERT_EQ(value[4][0], static_cast<float>(b.r));
    ASSERT_EQ(value[5][0], static_cast<float>(b.g));
    ASSERT_EQ(value[6][0], static_cast<float>(b.b));
  }
}

TEST(WritePly, HeaderIsExactlyTheDocumentedLayout) {
  ScratchDirectory dir;
  const auto path = dir.path() / "small.ply";
  writePly(path, smallMesh(), DisplayMapping{kPi, ToneCurve::Clip});
  const PlyFile ply = parsePly(readFile(path));
  const auto& h = ply.headerLines;
  ASSERT_GE(h.size(), 4u);
  EXPECT_EQ(h[0], "ply");
  EXPECT_EQ(h[1], "format binary_little_endian 1.0");
  EXPECT_NE(std::find(h.begin(), h.end(), "comment generated by radmesh"), h.end());
  // The display mapping is recorded: render reads the exposure and the curve back (ply_reader).
  EXPECT_NE(std::find(h.begin(), h.end(),
                      "comment red/green/blue: sRGB 8-bit, exposure 3.14159 on radiance B/pi, tonemap clip; radiosity_*: linear "
                      "radiosity"),
            h.end());
  EXPECT_EQ(h.back(), "end_header");
  // Element and property lines, in order (comments may sit anywhere before them).
  std::vector<std::string> structure;
  for (const auto& line : h)
    if (line.rfind("element", 0) == 0 || line.rfind("property", 0) == 0) structure.push_back(line);
  const std::vector<std::string> expected{
      "element vertex 6",           "property float x",           "property float y",    "property float z",
      "property uchar red",         "property uchar green",       "property uchar blue", "property float radiosity_r",
      "property float radiosity_g", "property float radiosity_b", "element face 3",      "property list uchar int vertex_indices",
      "property uchar red",         "property uchar green",       "property uchar blue", "property float radiosity_r",
      "property float radiosity_g", "property float radiosity_b",
  };
  EXPECT_EQ(structure, expected);
}

TEST(WritePly, BodyRoundTripsPositionsColoursAndRadiosity) {
  ScratchDirectory dir;
  const auto path = dir.path() / "small.ply";
  const ExportMesh mesh = smallMesh();
  for (double exposure : {kPi, 1.0, 17.5}) {
    writePly(path, mesh, DisplayMapping{exposure, ToneCurve::Clip});
    expectPlyMatches(parsePly(readFile(path)), mesh, exposure);
  }
  // Spot checks against hand-computed bytes, exposure π (display value = B):
  // B = 0.5 → 255·0.73536 = 187.5 → 188; B = 0.001 → 255·0.01292 = 3.29 → 3; B ≥ 1 → 255.
  writePly(path, mesh, DisplayMapping{kPi, ToneCurve::Clip});
  const PlyFile ply = parsePly(readFile(path));
  const auto& v0 = ply.element("vertex").values[0];
  EXPECT_EQ(v0[3][0], 0);
  EXPECT_EQ(v0[4][0], 3);
  EXPECT_EQ(v0[5][0], 188);
  EXPECT_EQ(ply.element("vertex").values[4][3][0], 255);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"small.ply"});
}

TEST(WritePly, LargeMeshCrossesChunkBoundariesIntact) {
  // 400×400 quads: 160 801 vertices × 27 B + 160 000 faces × 32 B ≈ 9.5 MB, nine 1 MiB chunks.
  ScratchDirectory dir;
  const auto path = dir.path() / "grid.ply";
  const ExportMesh mesh = gridMesh(400);
  writePly(path, mesh, DisplayMapping{2.0, ToneCurve::Clip});
  expectPlyMatches(parsePly(readFile(path)), mesh, 2.0);
}

TEST(WritePly, FaceWithMoreThan255VerticesIsWrittenAsItsFan) {
  // A PLY list count is a uchar. A 256-gon (a large leaf whose edges carry many neighbours'
  // T-vertices) is written as its PolygonFan: one more vertex at its area centroid with the
  // fan's centre value, and 256 triangles (centre, v_k, v_k+1) in the face's colour. A 255-gon
  // is still one face.
  ScratchDirectory dir;
  ExportMesh mesh;
  for (std::uint32_t i = 0; i < 256; ++i) {
    const double angle = 2 * kPi * i / 256;
    mesh.positions.emplace_back(std::cos(angle), std::sin(angle), 0);
    mesh.vertexRadiosity.push_back(Rgb::grey(i % 2 ? 1.0 : 0.5));
    mesh.faceVertices.push_back(i);
  }
  mesh.faceStart.push_back(256);
  mesh.faceRadiosity.push_back(Rgb::grey(0.75));
  writePly(dir.path() / "ring.ply", mesh, DisplayMapping{});
  const auto ply = parsePly(readFile(dir.path() / "ring.ply"));
  ASSERT_EQ(ply.element("vertex").values.size(), 257u);
  ASSERT_EQ(ply.element("face").values.size(), 256u);
  const PolygonFan fan = fanOf(mesh, 0);
  const auto& centre = ply.element("vertex").values[256];
  EXPECT_NEAR(centre[0][0], 0, 1e-6);  // the regular 256-gon's centroid is its centre
  EXPECT_NEAR(centre[1][0], 0, 1e-6);
  EXPECT_FLOAT_EQ(static_cast<float>(centre[6][0]), static_cast<float>(fan.centreRadiosity.r));
  for (std::size_t k = 0; k < 256; ++k) {
    const auto& face = ply.element("face").values[k];
    ASSERT_EQ(face[0].size(), 3u);
    EXPECT_EQ(face[0][0], 256);
    EXPECT_EQ(face[0][1], static_cast<double>(k));
    EXPECT_EQ(face[0][2], static_cast<double>((k + 1) % 256));
    EXPECT_FLOAT_EQ(static_cast<float>(face[4][0]), 0.75f);  // radiosity_r: the face's
  }
  // 255 vertices is still one face.
  mesh.positions.pop_back();
  mesh.vertexRadiosity.pop_back();
  mesh.faceVertices.pop_back();
  mesh.faceStart.back() = 255;
  writePly(dir.path() / "ring.ply", mesh, DisplayMapping{});
  EXPECT_EQ(parsePly(readFile(dir.path() / "ring.ply")).element("face").values[0][0].size(), 255u);
}

TEST(WritePly, InconsistentMeshThrowsAndWritesNothing) {
  ScratchDirectory dir;
  const auto path = dir.path() / "bad.ply";
  ExportMesh badIndex = smallMesh();
  badIndex.faceVertices[2] = 6;  // one past the last vertex
  EXPECT_THROW(writePly(path, badIndex, DisplayMapping{}), std::runtime_error);
  ExportMesh missingRadiosity = smallMesh();
  missingRadiosity.vertexRadiosity.pop_back();
  EXPECT_THROW(writePly(path, missingRadiosity, DisplayMapping{}), std::runtime_error);
  ExportMesh missingFaceRadiosity = smallMesh();
  missingFaceRadiosity.faceRadiosity.pop_back();
  EXPECT_THROW(writePly(path, missingFaceRadiosity, DisplayMapping{}), std::runtime_error);
  ExportMesh segment = smallMesh();
  addFace(segment, {0, 1}, Rgb{});
  EXPECT_THROW(writePly(path, segment, DisplayMapping{}), std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
  try {
    writePly(path, badIndex, DisplayMapping{});
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ply"), std::string::npos) << e.what();
  }
}

TEST(WritePly, NonexistentDirectoryThrowsAndLeavesNothing) {
  ScratchDirectory dir;
  const auto path = dir.path() / "missing" / "out.ply";
  try {
    writePly(path, smallMesh(), DisplayMapping{});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WritePly, EmptyMeshIsAValidFile) {
  ScratchDirectory dir;
  writePly(dir.path() / "empty.ply", ExportMesh{}, DisplayMapping{});
  const PlyFile ply = parsePly(readFile(dir.path() / "empty.ply"));
  EXPECT_EQ(ply.element("vertex").count, 0u);
  EXPECT_EQ(ply.element("face").count, 0u);
}

// A global locale with a decimal comma and digit grouping, as some user environments have.
struct CommaNumbers : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

TEST(Writers, IgnoreTheGlobalLocale) {
  ScratchDirectory dir;
  const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new CommaNumbers));
  const ExportMesh mesh = gridMesh(40);  // 1681 vertices: would print as "1.681" when grouped
  try {
    writePly(dir.path() / "grid.ply", mesh, DisplayMapping{0.5, ToneCurve::Clip});
    writeObj(dir.path() / "grid.obj", mesh, DisplayMapping{0.5, ToneCurve::Clip});
  } catch (...) {
    std::locale::global(previous);
    throw;
  }
  std::locale::global(previous);
  expectPlyMatches(parsePly(readFile(dir.path() / "grid.ply")), mesh, 0.5);
  const ObjFile obj = parseObj(readFile(dir.path() / "grid.obj"));
  EXPECT_EQ(obj.vertices.size(), mesh.positions.size());
  EXPECT_EQ(static_cast<float>(obj.vertices[1][0]), 0.37f) << "decimal point must be '.'";
}

// ---------------------------------------------------------------------------------------------
// OBJ

void expectObjMatches(const ObjFile& obj, const ExportMesh& mesh, double exposure) {
  ASSERT_EQ(obj.vertices.size(), mesh.positions.size());
  ASSERT_EQ(obj.faces.size(), mesh.faceCount());
  for (std::size_t v = 0; v < obj.vertices.size(); ++v) {
    const auto& value = obj.vertices[v];
    ASSERT_EQ(value.size(), 6u) << "v line " << v;
    const Vec3& p = mesh.positions[v];
    // 9 significant digits identify a float uniquely, so the parsed value rounds back exactly.
    ASSERT_EQ(static_cast<float>(value[0]), static_cast<float>(p.x()));
    ASSERT_EQ(static_cast<float>(value[1]), static_cast<float>(p.y()));
    ASSERT_EQ(static_cast<float>(value[2]), static_cast<float>(p.z()));
    const Rgb& b = mesh.vertexRadiosity[v];
    const double expected[3] = {referenceSrgb(exposure * b.r / kPi), referenceSrgb(exposure * b.g / kPi),
                                referenceSrgb(exposure * b.b / kPi)};
    for (int c = 0; c < 3; ++c) {
      // 6 decimals: rounding error at most 0.5e-6 (plus double noise far below that).
      ASSERT_NEAR(value[3 + c], expected[c], 0.5e-6 + 1e-12) << "vertex " << v << " channel " << c;
      ASSERT_GE(value[3 + c], 0.0);
      ASSERT_LE(value[3 + c], 1.0);
    }
  }
  for (std::size_t f = 0; f < obj.faces.size(); ++f) {
    const auto& indices = obj.faces[f];
    ASSERT_EQ(indices.size(), mesh.faceStart[f + 1] - mesh.faceStart[f]);
    for (std::size_t i = 0; i < indices.size(); ++i)
      ASSERT_EQ(indices[i], long{mesh.faceVertices[mesh.faceStart[f] + i]} + 1) << "face " << f;
  }
}

TEST(WriteObj, RoundTripsVerticesColoursAndFaces) {
  ScratchDirectory dir;
  const auto path = dir.path() / "small.obj";
  const ExportMesh mesh = smallMesh();
  writeObj(path, mesh, DisplayMapping{kPi, ToneCurve::Clip});
  const std::string text = readFile(path);
  const ObjFile obj = parseObj(text);
  expectObjMatches(obj, mesh, kPi);
  ASSERT_FALSE(obj.comments.empty());
  EXPECT_NE(obj.comments[0].find("radmesh"), std::string::npos);
  EXPECT_EQ(text.rfind("#", 0), 0u) << "the header comment comes first";
  EXPECT_NE(text.find("\n# vertex colours: sRGB in [0,1], exposure 3.14159274 on radiance B/pi, tonemap clip\n"),
            std::string::npos)
      << text;
  // Hand-checked line: vertex 0 has B = (0, 0.001, 0.5) → sRGB (0, 0.01292, 0.735357).
  EXPECT_NE(text.find("\nv 0 0 0 0.000000 0.012920 0.735357\n"), std::string::npos) << text;
  // Face lines exactly as OBJ wants them: 1-based, space separated.
  EXPECT_NE(text.find("\nf 1 2 3 4\n"), std::string::npos);
  EXPECT_NE(text.find("\nf 4 3 6\n"), std::string::npos);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"small.obj"});
}

TEST(WriteObj, PositionsRoundTripFloatEvenForAwkwardValues) {
  ScratchDirectory dir;
  ExportMesh mesh;
  // Values needing all 9 digits, tiny and huge magnitudes, negatives.
  mesh.positions = {{0.1, -1.0 / 3.0, 16777217.0}, {1e-30, -3.4e38, 123456.789}, {2.0 / 3.0, 1e-7, -0.0}};
  mesh.vertexRadiosity.assign(3, Rgb::grey(0.2));
  addFace(mesh, {0, 1, 2}, Rgb::grey(0.2));
  writeObj(dir.path() / "t.obj", mesh, DisplayMapping{});
  expectObjMatches(parseObj(readFile(dir.path() / "t.obj")), mesh, 1.0);
}

TEST(WriteObj, LargeMeshRoundTrips) {
  // 300×300 quads ≈ 90 k vertex lines of ~50 bytes: several 1 MiB chunks.
  ScratchDirectory dir;
  const ExportMesh mesh = gridMesh(300);
  writeObj(dir.path() / "grid.obj", mesh, DisplayMapping{3.0, ToneCurve::Clip});
  expectObjMatches(parseObj(readFile(dir.path() / "grid.obj")), mesh, 3.0);
}

TEST(WriteObj, ErrorsLeaveNothingBehind) {
  ScratchDirectory dir;
  EXPECT_THROW(writeObj(dir.path() / "missing" / "out.obj", smallMesh(), DisplayMapping{}), std::runtime_error);
  ExportMesh bad = smallMesh();
  bad.faceVertices[0] = 99;
  EXPECT_THROW(writeObj(dir.path() / "bad.obj", bad, DisplayMapping{}), std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MeshFileOptions, PositionsAreScaledAndTheUnitRecordedInPlyAndObj) {
  // Scale 0.001 (a scene in mm written in metres): each stored float is the float of the scaled
  // double, exactly; colours and radiosity do not change.
  ScratchDirectory dir;
  const ExportMesh mesh = smallMesh();
  const MeshFileOptions metres{0.001, "m"};
  writePly(dir.path() / "a.ply", mesh, DisplayMapping{kPi, ToneCurve::Clip}, metres);
  const std::string plyBytes = readFile(dir.path() / "a.ply");
  const PlyFile ply = parsePly(plyBytes);
  EXPECT_NE(std::find(ply.headerLines.begin(), ply.headerLines.end(), "comment units: m"), ply.headerLines.end());
  const PlyElement& vertex = ply.element("vertex");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int i = 0; i < 3; ++i) ASSERT_EQ(vertex.values[v][i][0], static_cast<float>(mesh.positions[v][i] * 0.001));
  ExportMesh scaled = mesh;
  for (Vec3& p : scaled.positions) p *= 0.001;
  expectPlyMatches(ply, scaled, kPi);

  writeObj(dir.path() / "a.obj", mesh, DisplayMapping{kPi, ToneCurve::Clip}, metres);
  const std::string objText = readFile(dir.path() / "a.obj");
  EXPECT_NE(objText.find("\n# units: m\n"), std::string::npos) << objText;
  expectObjMatches(parseObj(objText), scaled, kPi);

  // Without a unit nothing is said; a bad scale or a unit with a line break writes nothing.
  writeObj(dir.path() / "b.obj", mesh, DisplayMapping{});
  EXPECT_EQ(readFile(dir.path() / "b.obj").find("# units"), std::string::npos);
  for (const MeshFileOptions& bad : {MeshFileOptions{0, "m"}, MeshFileOptions{-1, ""},
                                     MeshFileOptions{std::numeric_limits<double>::infinity(), ""}, MeshFileOptions{1, "m\nx"}}) {
    EXPECT_THROW(writePly(dir.path() / "bad.ply", mesh, DisplayMapping{}, bad), std::runtime_error);
    EXPECT_THROW(writeObj(dir.path() / "bad.obj", mesh, DisplayMapping{}, bad), std::runtime_error);
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.obj", "a.ply", "b.obj"}));
}

TEST(MeshFileOptions, PositionOffsetRestoresTheFileCoordinatesBeforeTheScale) {
  // A scene moved near the origin (Scene::origin = (1e6, 2e6, -3e6) mm) written in metres: each
  // stored float is the float of (p + offset)·scale, in PLY and OBJ alike.
  ScratchDirectory dir;
  const ExportMesh mesh = smallMesh();
  MeshFileOptions far{0.001, "m"};
  far.positionOffset = Vec3(1e6, 2e6, -3e6);
  ExportMesh expected = mesh;
  for (Vec3& p : expected.positions) p = (p + far.positionOffset) * 0.001;
  writePly(dir.path() / "far.ply", mesh, DisplayMapping{kPi, ToneCurve::Clip}, far);
  const PlyFile ply = parsePly(readFile(dir.path() / "far.ply"));
  const PlyElement& vertex = ply.element("vertex");
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int i = 0; i < 3; ++i) ASSERT_EQ(vertex.values[v][i][0], static_cast<float>(expected.positions[v][i]));
  writeObj(dir.path() / "far.obj", mesh, DisplayMapping{kPi, ToneCurve::Clip}, far);
  expectObjMatches(parseObj(readFile(dir.path() / "far.obj")), expected, kPi);
  // A non-finite offset writes nothing.
  far.positionOffset.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(writePly(dir.path() / "nan.ply", mesh, DisplayMapping{}, far), std::runtime_error);
  EXPECT_THROW(writeObj(dir.path() / "nan.obj", mesh, DisplayMapping{}, far), std::runtime_error);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"far.obj", "far.ply"}));
}

TEST(WriteObj, ReplacesAnExistingFile) {
  ScratchDirectory dir;
  const auto path = dir.path() / "out.obj";
  std::ofstream(path) << "stale content\n";
  writeObj(path, smallMesh(), DisplayMapping{});
  EXPECT_EQ(parseObj(readFile(path)).vertices.size(), 6u);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.obj"});
}

}  // namespace
}  // namespace radmesh
