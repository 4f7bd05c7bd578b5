// Test helpers for the exported triangle meshes: run radmesh, read its .glb, triangulated PLY
// and OBJ back (independently of radmesh's own readers), count T-junctions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace radmesh::test {

using Point = std::array<double, 3>;

/// A triangle mesh as read back from a file: positions and index triples.
struct Triangles {
  std::vector<Point> positions;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

/// The whole file as bytes; throws std::runtime_error naming it if it cannot be read.
std::string readFile(const std::filesystem::path& path);

/// Runs the radmesh executable (RADMESH_EXE) with args (shell-quoted) in dir, with no
/// RADMESH_DATA_DIR set; returns the exit code, its stderr into err.
int runRadmesh(const std::filesystem::path& dir, const std::vector<std::string>& args, std::string& err);

/// Positions and faces of a binary little-endian PLY with float x y z first in the vertex
/// element and the vertex_indices list first in the face element (radmesh's layout, read here
/// independently of its reader: property sizes from the header). Throws on a non-triangle face.
Triangles readPlyTriangles(const std::filesystem::path& path);

/// Positions and faces of an OBJ with `v x y z ...` and triangle `f a b c` lines (1-based).
Triangles readObjTriangles(const std::filesystem::path& path);

/// Positions and faces of a .glb's first primitive, read by tinygltf.
Triangles readGlbTriangles(const std::filesystem::path& path);

/// T-junctions of a triangle mesh: (vertex position, triangle edge) pairs where the position
/// lies within tol of the edge's segment but farther than tol from both of its ends, with tol
/// = relativeTolerance × the bounding-box diagonal. Each undirected edge (by its two positions)
/// and each distinct position count once. Cost O(vertices + edges × (edge length / cell + 1))
/// with a uniform grid of cells. firstExample describes one junction.
std::size_t countTJunctions(const Triangles& mesh, double relativeTolerance, std::string& firstExample);

}  // namespace radmesh::test
