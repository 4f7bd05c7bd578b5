// Which patches lie inside a solid: a floor piece under a block that stands on it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "scene/scene.h"
#include "visibility/visibility.h"

namespace radmesh {

/// The patches among `candidates` that lie inside a closed solid: from the patch's centroid,
/// every one of 15 fixed directions over its lit hemisphere (the normal, and rings at 40° and
/// 75° from it) first meets the back of a surface. Solids' faces point out of them, so a point
/// under a block standing on a floor sees only the block's inner sides; a point under a table
/// sees the room past the legs, and an open hemisphere lets a ray escape. Ascending, a subset of
/// candidates. Cost: 15 closest-hit rays per candidate.
std::vector<std::uint32_t> patchesInsideSolids(const Scene& scene, const Visibility& visibility,
                                               std::span<const std::uint32_t> candidates);

}  // namespace radmesh
