// End-to-end conformity test: the triangle meshes radmesh writes (.glb, --triangulate PLY/OBJ)
// of both built-in scenes have no T-junction anywhere, across surfaces included.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

namespace {

namespace fs = std::filesystem;

using Point = std::array<double, 3>;

/// A triangle mesh as read back from a file: positions and index triples.
struct Triangles {
  std::vector<Point> positions;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs radmesh with args (shell-quoted) in dir; returns the exit code, stderr into err.
int runRadmesh(const fs::path& dir, const std::vector<std::string>& args, std::string& err) {
  auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string command = "cd " + quote(dir.string()) + " && env -u RADMESH_DATA_DIR " + quote(RADMESH_EXE);
  for (const auto& a : args) command.append(" ").append(quote(a));
  command.append(" >/dev/null 2>").append(quote((dir / "stderr").string())).append(" </dev/null");
  const int status = std::system(command.c_str());
  err = readFile(dir / "stderr");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

/// Positions and faces of a binary little-endian PLY with float x y z first in the vertex
/// element and the vertex_indices list first in the face element (radmesh's layout, read here
/// independently of its reader: property sizes from the header).
Triangles readPlyTriangles(const fs::path& path) {
  const std::string bytes = readFile(path);
  const std::string endHeader = "end_header\n";
  const std::size_t headerEnd = bytes.find(endHeader);
  if (headerEnd == std::string::npos) throw std::runtime_error("PLY without end_header");
  std::istringstream header(bytes.substr(0, headerEnd));
  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<std::pair<std::string, std::string>> properties;  // (type or "list:<count>:<index>", name)
  };
  std::vector<Element> elements;
  std::string line;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "element") {
      Element e;
      words >> e.name >> e.count;
      elements.push_back(e);
    } else if (keyword == "property") {
      std::string type, name;
      words >> type;
      if (type == "list") {
        std::string countType, indexType;
        words >> countType >> indexType;
        type = "list:" + countType + ":" + indexType;
      }
      words >> name;
      elements.back().properties.emplace_back(type, name);
    }
  }
  auto size = [](const std::string& type) -> std::size_t {
    if (type == "uchar" || type == "char") return 1;
    if (type == "float" || type == "int" || type == "uint") return 4;
    throw std::runtime_error("unexpected PLY type " + type);
  };
  std::size_t at = headerEnd + endHeader.size();
  auto take = [&](std::size_t n) {
    if (at + n > bytes.size()) throw std::runtime_error("PLY body ends early");
    const char* p = bytes.data() + at;
    at += n;
    return p;
  };
  Triangles out;
  for (const Element& e : elements) {
    for (std::size_t i = 0; i < e.count; ++i) {
      Point p{};
      for (const auto& [type, name] : e.properties) {
        if (type.rfind("list:", 0) == 0) {
          const std::uint8_t n = static_cast<std::uint8_t>(*take(1));
          if (n != 3) throw std::runtime_error("a face with " + std::to_string(n) + " vertices in a triangle PLY");
          std::array<std::uint32_t, 3> f{};
          for (auto& index : f) std::memcpy(&index, take(4), 4);
          out.faces.push_back(f);
          continue;
        }
        const char* v = take(size(type));
        if (e.name == "vertex" && (name == "x" || name == "y" || name == "z")) {
          float x;
          std::memcpy(&x, v, 4);
          p[name == "x" ? 0 : name == "y" ? 1 : 2] = x;
        }
      }
      if (e.name == "vertex") out.positions.push_back(p);
    }
  }
  return out;
}

/// Positions and faces of an OBJ with `v x y z ...` and triangle `f a b c` lines (1-based).
Triangles readObjTriangles(const fs::path& path) {
  std::istringstream in(readFile(path));
  Triangles out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "v") {
      Point p{};
      words >> p[0] >> p[1] >> p[2];
      out.positions.push_back(p);
    } else if (keyword == "f") {
      std::vector<std::uint32_t> f;
      std::string corner;
      while (words >> corner) f.push_back(static_cast<std::uint32_t>(std::stoul(corner.substr(0, corner.find('/')))) - 1);
      if (f.size() != 3) throw std::runtime_error("a face with " + std::to_string(f.size()) + " vertices in a triangle OBJ");
      out.faces.push_back({f[0], f[1], f[2]});
    }
  }
  return out;
}

/// Positions and faces of a .glb's first primitive, read by tinygltf.
Triangles readGlbTriangles(const fs::path& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) throw std::runtime_error("tinygltf: " + err);
  const tinygltf::Primitive& primitive = model.meshes.at(0).primitives.at(0);
  auto bytesOf = [&](const tinygltf::Accessor& a, std::size_t elementSize, std::size_t i) {
    const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
    const std::size_t stride = view.byteStride ? view.byteStride : elementSize;
    return model.buffers.at(static_cast<std::size_t>(view.buffer)).data.data() + view.byteOffset + a.byteOffset + i * stride;
  };
  Triangles out;
  const tinygltf::Accessor& position = model.accessors.at(static_cast<std::size_t>(primitive.attributes.at("POSITION")));
  for (std::size_t i = 0; i < position.count; ++i) {
    float xyz[3];
    std::memcpy(xyz, bytesOf(position, 12, i), 12);
    out.positions.push_back({xyz[0], xyz[1], xyz[2]});
  }
  const tinygltf::Accessor& indices = model.accessors.at(static_cast<std::size_t>(primitive.indices));
  if (indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) throw std::runtime_error("expected uint32 indices");
  for (std::size_t i = 0; i + 2 < indices.count; i += 3) {
    std::array<std::uint32_t, 3> f{};
    for (std::size_t k = 0; k < 3; ++k) std::memcpy(&f[k], bytesOf(indices, 4, i + k), 4);
    out.faces.push_back(f);
  }
  return out;
}

/// T-junctions of a triangle mesh: (vertex position, triangle edge) pairs where the position
/// lies within tol of the edge's segment but farther than tol from both of its ends, with tol
/// = relativeTolerance × the bounding-box diagonal. Each undirected edge (by its two positions)
/// and each distinct position count once. Points are bucketed in a uniform grid and each edge
/// visits the cells around points spaced one cell apart along it, so the cost is
/// O(vertices + edges × (edge length / cell + 1)). firstExample describes one junction.
std::size_t countTJunctions(const Triangles& mesh, double relativeTolerance, std::string& firstExample) {
  std::set<Point> distinct(mesh.positions.begin(), mesh.positions.end());
  const std::vector<Point> points(distinct.begin(), distinct.end());
  if (points.empty()) return 0;
  Point lo = points[0], hi = points[0];
  for (const Point& p : points)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  const double diagonal =
      std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double tol = relativeTolerance * diagonal;
  const double cell = std::max(diagonal / std::sqrt(static_cast<double>(points.size())), diagonal * 1e-5);
  using Cell = std::array<long long, 3>;
  auto cellOf = [&](const Point& p) {
    return Cell{static_cast<long long>(std::floor((p[0] - lo[0]) / cell)),
                static_cast<long long>(std::floor((p[1] - lo[1]) / cell)),
                static_cast<long long>(std::floor((p[2] - lo[2]) / cell))};
  };
  std::map<Cell, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < points.size(); ++i) grid[cellOf(points[i])].push_back(i);

  std::set<std::pair<Point, Point>> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const Point& a = mesh.positions.at(f[k]);
      const Point& b = mesh.positions.at(f[(k + 1) % 3]);
      edges.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a));
    }
  std::size_t count = 0;
  for (const auto& [a, b] : edges) {
    Point d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double length2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double length = std::sqrt(length2);
    if (length <= 2 * tol) continue;
    std::set<std::size_t> seen;
    const auto steps = static_cast<long long>(std::ceil(length / cell));
    for (long long s = 0; s <= steps; ++s) {
      const double u = static_cast<double>(s) / static_cast<double>(steps);
      const Cell c = cellOf({a[0] + u * d[0], a[1] + u * d[1], a[2] + u * d[2]});
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (std::size_t i : it->second) {
              if (!seen.insert(i).second) continue;
              const Point& p = points[i];
              const Point ap{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
              const double t = (ap[0] * d[0] + ap[1] * d[1] + ap[2] * d[2]) / length2;
              if (t * length <= tol || (1 - t) * length <= tol) continue;  // at (or beyond) an end
              double off2 = 0;
              for (int k = 0; k < 3; ++k) off2 += (ap[k] - t * d[k]) * (ap[k] - t * d[k]);
              if (off2 > tol * tol) continue;
              if (count++ == 0) {
                std::ostringstream text;
                text << "(" << p[0] << ", " << p[1] << ", " << p[2] << ") inside edge (" << a[0] << ", " << a[1] << ", " << a[2]
                     << ")-(" << b[0] << ", " << b[1] << ", " << b[2] << ")";
                firstExample = text.str();
              }
            }
          }
    }
  }
  return count;
}

/// Tolerance of the count: 1e-6 of the scene's size, far above float rounding of the stored
/// positions (~6e-8 of a coordinate) and far below the smallest element either scene gets.
constexpr double kRelativeTolerance = 1e-6;

TEST(TJunctionCounter, FindsAVertexInsideAnotherTrianglesEdgeAndNothingInAConformingFan) {
  // Two triangles sharing the edge (0,0,0)-(2,0,0) on one side and split at (1,0,0) on the other.
  Triangles cracked{{{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, -1, 0}, {2, -1, 0}},
                    {{{0, 1, 2}}, {{0, 4, 3}}, {{3, 4, 5}}, {{3, 5, 1}}}};
  std::string example;
  EXPECT_EQ(countTJunctions(cracked, kRelativeTolerance, example), 1u) << example;
  Triangles conforming = cracked;
  conforming.faces[0] = {0, 3, 2};
  conforming.faces.push_back({3, 1, 2});
  EXPECT_EQ(countTJunctions(conforming, kRelativeTolerance, example), 0u) << example;
}

class BuiltinSceneConformity : public ::testing::TestWithParam<const char*> {};

TEST_P(BuiltinSceneConformity, GlbTriangulatedPlyAndObjAndLightmappedGlbHaveNoTJunction) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path dir = fs::temp_directory_path() / ("radmesh-conformity-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  // The default solver settings, as a user runs them; --rays only bounds the test's run time.
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "-o", "m.glb"}, err), 0) << err;
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "--triangulate", "-o", "t.ply", "-o", "t.obj"}, err),
            0)
      << err;
  std::string example;
  const Triangles glb = readGlbTriangles(dir / "m.glb");
  const Triangles ply = readPlyTriangles(dir / "t.ply");
  const Triangles obj = readObjTriangles(dir / "t.obj");
  ASSERT_GT(glb.faces.size(), 100u);
  EXPECT_EQ(countTJunctions(glb, kRelativeTolerance, example), 0u) << "glb, e.g. " << example;
  EXPECT_EQ(countTJunctions(ply, kRelativeTolerance, example), 0u) << "triangulated PLY, e.g. " << example;
  EXPECT_EQ(countTJunctions(obj, kRelativeTolerance, example), 0u) << "triangulated OBJ, e.g. " << example;
  // The lightmapped glb holds the lightmap's chart-split triangles: conforming as well.
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "--lightmap", "l.exr", "-o", "l.glb"}, err), 0)
      << err;
  EXPECT_EQ(countTJunctions(readGlbTriangles(dir / "l.glb"), kRelativeTolerance, example), 0u)
      << "lightmapped glb, e.g. " << example;
  fs::remove_all(dir);
}

TEST_P(BuiltinSceneConformity, SimplifiedGlbAndPlyHaveNoTJunctionAndDoNotDependOnTheThreads) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path dir = fs::temp_directory_path() / ("radmesh-conformity-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  ASSERT_EQ(runRadmesh(dir, {"refine", GetParam(), "-q", "--rays", "20000", "-o", "m.glb"}, err), 0) << err;
  for (const char* threads : {"1", "2"}) {
    const std::string t(threads);
    ASSERT_EQ(runRadmesh(dir,
                         {"refine", GetParam(), "-q", "--rays", "20000", "--threads", t, "--simplify", "2", "-o",
                          "s" + t + ".glb", "-o", "s" + t + ".ply"},
                         err),
              0)
        << err;
  }
  std::string example;
  const Triangles full = readGlbTriangles(dir / "m.glb");
  const Triangles glb = readGlbTriangles(dir / "s1.glb");
  const Triangles ply = readPlyTriangles(dir / "s1.ply");
  EXPECT_LT(glb.faces.size(), full.faces.size());
  EXPECT_EQ(ply.faces.size(), glb.faces.size()) << "every output takes the same simplified triangles";
  EXPECT_EQ(countTJunctions(glb, kRelativeTolerance, example), 0u) << "simplified glb, e.g. " << example;
  EXPECT_EQ(countTJunctions(ply, kRelativeTolerance, example), 0u) << "simplified PLY, e.g. " << example;
  EXPECT_EQ(readFile(dir / "s1.glb"), readFile(dir / "s2.glb")) << "1 and 2 threads differ";
  EXPECT_EQ(readFile(dir / "s1.ply"), readFile(dir / "s2.ply")) << "1 and 2 threads differ";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Scenes, BuiltinSceneConformity, ::testing::Values("cornell-box", "cube-room"), [](const auto& param) {
  std::string n = param.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

}  // namespace
