// prepareScene(): cutAtContacts, then the hidden pieces found by a ray fan and removed; readPreparedScene().
#include "app/scene_preparation.h"

#include <cstdio>

#include "scene/contact_cuts.h"
#include "scene/scene_reader.h"
#include "visibility/inside_solids.h"
#include "visibility/visibility.h"

namespace radmesh::app {

std::string ScenePreparation::summary() const {
  if (cutPatches == 0) return {};
  char text[256];
  std::snprintf(text, sizeof text,
                "contact cuts: %zu patch%s cut along the surfaces standing on them (or for their shape) into %zu pieces; %zu hidden inside "
                "solids removed (area %.4g)",
                cutPatches, cutPatches == 1 ? "" : "es", pieces, hiddenPieces, hiddenArea);
  return text;
}

ScenePreparation prepareScene(Scene& scene, bool contactCuts) {
  ScenePreparation done;
  done.contactCuts = contactCuts;
  if (!contactCuts) return done;
  const ContactCuts cuts = cutAtContacts(scene);
  done.cutPatches = cuts.cutPatches;
  done.pieces = cuts.pieces.size();
  if (cuts.pieces.empty()) return done;
  std::vector<std::uint32_t> hidden;
  {
    const Visibility visibility(scene);
    hidden = patchesInsideSolids(scene, visibility, cuts.pieces);
  }
  done.hiddenPieces = hidden.size();
  for (std::uint32_t p : hidden) done.hiddenArea += scene.patches[p].area;
  removePatches(scene, hidden);
  return done;
}

PreparedScene readPreparedScene(const std::filesystem::path& path, const SceneLighting& lighting, bool contactCuts) {
  PreparedScene out;
  out.scene = readScene(path, lighting);
  out.patchesRead = out.scene.patches.size();
  out.preparation = prepareScene(out.scene, contactCuts);
  return out;
}

}  // namespace radmesh::app
