// VertexSharing: one scene position per (OBJ vertex, smooth surface of one material).
#include "scene/vertex_sharing.h"

namespace radmesh::obj {
namespace {

constexpr double kSharingCosine = 0.999;  // normals closer than ~2.6° are one smooth surface

}  // namespace

void VertexSharing::addObjVertex(const Vec3& p) {
  objPositions_.push_back(p);
  cornerUses_.emplace_back();
}

std::uint32_t VertexSharing::sceneIndex(std::size_t objVertex, std::uint32_t material, const Vec3& normal) {
  auto& uses = cornerUses_[objVertex];
  for (const CornerUse& use : uses) {
    if (use.material == material && use.normal.dot(normal) > kSharingCosine) return use.index;
  }
  auto index = static_cast<std::uint32_t>(positions_.size());
  positions_.push_back(objPositions_[objVertex]);
  uses.push_back({material, normal, index});
  return index;
}

}  // namespace radmesh::obj
