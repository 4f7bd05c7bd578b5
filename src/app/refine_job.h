// What one refine run is asked to do: the typed form of every refine setting (settings.h is
// the schema that fills it from a command line, a manifest or a config file).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/units.h"
#include "display/vertex_gather.h"
#include "eval/reference.h"
#include "scene/lighting.h"
#include "solver/options.h"
#include "surface/display.h"

namespace radmesh::app {

/// Everything one refine run needs. Paths are as the user gave them. The defaults here are
/// the defaults of every front end (the settings schema reads them from a RefineJob{}).
struct RefineJob {
  /// The library's vertex gather defaults, which are refine's: the display fields below start
  /// from them.
  static constexpr VertexGatherOptions kDisplayGather{};

  std::string scene;  ///< OBJ path or built-in scene name
  /// Mesh files; the format follows the extension. May be empty when the caller takes the
  /// mesh in memory (RunRequests::keepPolygons), e.g. `render SCENE`.
  std::vector<std::string> outputs;
  std::string report;  ///< JSON report path, empty for none
  /// Light added to the scene as it is read (--emission, --sky; scene/lighting.h).
  SceneLighting lighting;
  /// Hierarchical Monte Carlo ("hmc", solver/hierarchical_mc.h) or deterministic link
  /// refinement with Jacobi gathering ("gather", solver/gathering.h).
  SolverKind solverKind = SolverKind::MonteCarlo;
  std::optional<double> epsilon;  ///< unset: the oracle's default ε (solver.oracle)
  double exposure = 0;            ///< 0: automatic
  /// How display values above the exposure's white become 8-bit and glTF colours (and PNG
  /// lightmaps): the hue-preserving shoulder, or a per-channel clip.
  ToneCurve tonemap = ToneCurve::Shoulder;
  bool triangulate = false;
  /// Cut patches along the surfaces standing on them and drop the pieces hidden inside solids
  /// (app/scene_preparation.h), so no element straddles a contact line.
  bool contactCuts = true;
  /// Display-mesh simplification (mesh/simplify.h): the largest change of a shown colour at
  /// every removed vertex, in linear display levels (1/255 of white, after the exposure and
  /// tone curve). 0: off (every leaf and T-vertex fan written).
  double simplify = 0;
  /// The scene's length unit; unset: the unit its OBJ names (`# radmesh units`), else metres
  /// (assumed, and the run says so).
  std::optional<LengthUnit> sceneUnit;
  /// The length unit of the written positions. Unset ("auto"): metres for .glb (glTF's unit),
  /// the scene's own for PLY and OBJ; outputInSceneUnit ("scene"): every file in the scene's.
  std::optional<LengthUnit> outputUnit;
  bool outputInSceneUnit = false;
  /// Face budget: when set, ε is searched (starting from epsilon or the oracle's default) so
  /// that the mesh has at most this many leaves (= polygon faces written; --triangulate writes
  /// more triangles), as close to it as up to 12 solves get (solver/face_budget.h). The mesh
  /// written is the best trial's.
  std::optional<std::size_t> maxFaces;
  /// Measure the solved mesh against the path-traced reference (eval/), computed once per
  /// scene content and settings and cached in referenceCache (empty: the default cache
  /// directory).
  bool measureError = false;
  ReferenceOptions reference;
  std::string referenceCache;
  /// Without measureError: measure anyway when the reference is already cached (nothing is
  /// computed), so a plain `refine` of a scene someone measured before reports its error.
  bool measureErrorIfCached = false;
  /// With measureError: global lines for the discretisation error Δ (eval/discretisation.h);
  /// 0 skips it, −1 picks 8000 × leaves within [1e6, 1.6e7] (Id's estimate needs many lines
  /// per leaf pair).
  std::int64_t discretisationLines = -1;
  /// EXR atlas path (empty: none); every .obj output then carries its UVs and an MTL beside
  /// it. texelSize: world units per texel, 0 for automatic (atlas ~1024²).
  std::string lightmap;
  double texelSize = 0;
  /// Rays per vertex (and plane meeting there) of the vertex gather that evaluates the
  /// displayed radiosity at each vertex (display/vertex_gather.h): half shadow rays towards the
  /// emitters, half bounce rays reading the solved leaves. 0: vertex values are area-weighted
  /// averages of the leaves around them.
  ///
  /// The display pass's defaults are the library's (display/vertex_gather.h), read from
  /// kDisplayGather; app::displayGatherOptions() turns these fields back into those options.
  int vertexRays = kDisplayGather.lightSamples + kDisplayGather.bounceRays;
  /// VertexGatherOptions::nearHitRadius of the vertex gather and the display refinement:
  /// bounce rays landing closer than this × √(hit leaf's area) gather again where they land.
  /// 0: off (why R = 1: VertexGatherOptions::nearHitRadius).
  double nearHitRadius = kDisplayGather.nearHitRadius;
  /// VertexGatherOptions::relativeError: a gathered point (vertex, fit point, display test
  /// point) whose standard error exceeds this × its luminance is gathered again afresh with up
  /// to 16× the rays, the noisiest first, within the rays of the first estimates again (so at
  /// most 2× the gather's rays). 0: off, the default (with 4 fit points per face, 0.05 lowered
  /// the Cornell box's error 8 % for 1.65× the gather's rays; 16 fit points without it do
  /// better for fewer rays; README).
  double vertexPrecision = kDisplayGather.relativeError;
  /// VertexGatherOptions::adaptiveError: each gathered point's stopping rule (a pilot, then
  /// the rays that bring its standard error to this × its luminance, at most vertexRays;
  /// fit points at 2× it, at most fitRays). 0: every point gets every ray.
  double vertexError = kDisplayGather.adaptiveError;
  /// Rays per fit point (VertexGatherOptions::fitRaysPerPoint); 0: vertexRays.
  int fitRays = kDisplayGather.fitRaysPerPoint;
  /// VertexGatherOptions::vertexBounceFactor: the mesh vertices' bounce rays, × vertexRays / 2.
  /// 4: with the fit's near hits read off the vertices, the Cornell box's raw Gouraud error
  /// at 0.68× the rays of 6312ffd's defaults (docs/performance.md).
  int vertexBounceFactor = kDisplayGather.vertexBounceFactor;
  /// VertexGatherOptions::indirectReuse: fit points on faces no wider than this × their
  /// corners' harmonic hit distance take their indirect light from the corners. 0: off.
  double indirectReuse = kDisplayGather.indirectReuse;
  /// Points per leaf face gathered for the vertex fit (display/vertex_fit.h): vertex values
  /// that are the least-squares fit of the radiosity gathered over the faces, not the
  /// radiosity at the vertices. 0: the latter. Needs vertexRays > 0. 16, not 4: the Cornell
  /// box's corrected error −20 % and its blocks' faces within 1 % in every run, for 1.3× the
  /// rays of 4 points with the precision pass (README).
  int vertexFit = kDisplayGather.fitPointsPerFace;
  /// Share of the faces that the display refinement adds after the solve
  /// (display/display_refine.h), splitting where the Gouraud surface is furthest from the
  /// gathered radiosity; with maxFaces the solver gets the rest of the budget, without it the
  /// refinement grows the solved mesh by 1/(1 − share). 0: none. Needs vertexRays > 0.
  double displayShare = 0.5;
  /// Bits per EXR channel: 16 (half float, up to 65504) or 32 (float, for brighter B).
  int lightmapFloatBits = 16;
  /// Solver settings; the oracle is solver.oracle, and solver.epsilon is resolved from
  /// `epsilon` by checkJob().
  SolverOptions solver;
};

}  // namespace radmesh::app
