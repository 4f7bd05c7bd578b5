// VertexSharing: OBJ vertices become scene positions shared only within one smooth surface of one material.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace radmesh::obj {

/// The OBJ file's vertices and the scene positions made from them. Patch corners that use the
/// same OBJ vertex share one scene position only when they have the same material and normals
/// closer than ~2.6° (cosine > 0.999): one smooth surface. Elsewhere (a cube's edge, a change
/// of material) each side gets its own copy, so the mesh never shares a vertex across a crease.
class VertexSharing {
 public:
  /// Appends the next OBJ vertex (ids count from 0 in file order).
  void addObjVertex(const Vec3& p);

  /// The OBJ vertices read so far, by id.
  const std::vector<Vec3>& objPositions() const { return objPositions_; }

  /// Scene position index of OBJ vertex objVertex (< objPositions().size()) used by a patch of
  /// `material` with unit `normal`: an earlier one of the same surface, or a new copy. O(uses of
  /// the vertex).
  std::uint32_t sceneIndex(std::size_t objVertex, std::uint32_t material, const Vec3& normal);

  /// The scene positions, moved out (the object is left without them).
  std::vector<Vec3> takeScenePositions() { return std::move(positions_); }

 private:
  // One OBJ corner use: which scene position it became, for which material and normal.
  struct CornerUse {
    std::uint32_t material;
    Vec3 normal;
    std::uint32_t index;
  };

  std::vector<Vec3> objPositions_;
  std::vector<std::vector<CornerUse>> cornerUses_;  // per OBJ vertex
  std::vector<Vec3> positions_;
};

}  // namespace radmesh::obj
