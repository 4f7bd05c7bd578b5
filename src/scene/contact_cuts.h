// Contact cuts: a patch is cut along the edges of the surfaces that stand on it, so no element straddles a contact line, into well-shaped pieces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "scene/scene.h"

namespace radmesh {

/// What cutAtContacts changed.
struct ContactCuts {
  std::size_t cutPatches = 0;          ///< input patches that were cut
  std::vector<std::uint32_t> pieces;   ///< patches of the new scene that came from a cut, ascending
};

/// Cuts every patch along the contact lines on it: the edges of other patches that lie in its
/// plane, belong to a patch standing on its lit side (not coplanar with it, no corner behind
/// it), and cross its interior — a block standing on a floor, a cupboard against a wall. Why:
/// an element that straddles such a line averages lit and hidden radiosity, and shoots part of
/// its power into the solid standing on it, where it is lost (issue 10).
///
/// Each contact edge splits the pieces it crosses along its full line, within those pieces
/// only, so afterwards every contact edge lies on piece boundaries. But first a piece much larger
/// than the edges in it (more than 3 × the longest) is split across its long side, away from
/// them, so that their lines cut a piece of a few footprints round them, not the whole floor
/// into strips; and every quad or cut piece longer than 3 × its width is split across its middle
/// (issue 24: a quadtree keeps its patch's shape, so an elongated patch gives elongated faces,
/// and the Gouraud floor showed streaks along them). A triangle nothing stands on is kept as
/// it is. Pieces are convex; each becomes a triangle or quad, or (more corners) quads and a
/// triangle fanned from its first corner. Pieces keep their patch's material, normal and source
/// line; the two sides of a cut share its new vertices, and a piece's edge may carry a
/// neighbour's cut vertex in its middle (a T-vertex, as between quadtree leaves; conformed()
/// mends it in the exports).
/// A patch is cut along the outline of a closed gap too: a face parallel to it, facing it, at most
/// kClosedGap·D in front of it (a bookcase's back 1 mm from its wall), so the part that sees
/// only that face is a patch of its own and its near-black radiosity is not averaged with the
/// lit wall's (issue 24: the back of a bookcase 1 mm from a wall read 0.0064 where the path
/// tracer reads 4e-5).
/// Tolerances are fractions of the scene's bounding-box diagonal D: 1e-7·D off the plane and
/// from a line. Deterministic. Cost: a grid of the edges, then per patch the edges near its box.
ContactCuts cutAtContacts(Scene& scene);

/// The largest gap, as a fraction of the scene's bounding-box diagonal, that cutAtContacts()
/// treats as closed (7 mm in a 5 × 4 × 2.6 m room, 1 mm in the Cornell box).
inline constexpr double kClosedGap = 1e-3;

/// Removes the patches listed in `remove` (ascending, unique, in range) and the positions only
/// they used, renumbering the rest in order. Cost O(positions + patches).
void removePatches(Scene& scene, std::span<const std::uint32_t> remove);

}  // namespace radmesh
