// `radmesh refine`: scene -> hierarchical radiosity with an oracle -> lit mesh files.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "app/pipeline.h"
#include "app/report.h"
#include "commands.h"
#include "console.h"
#include "setting_options.h"
#include "terminal.h"

namespace radmesh::cli {

namespace {

struct RefineArguments {
  app::RefineJob job;
  bool quiet = false;
  std::string quality = "default";
  std::unique_ptr<SettingOptions> settings;
};

/// --quality draft: a coarse answer fast. A short solve (20 000 first-iteration rays, 4
/// iterations, none averaged, 16 rays per leaf) and a 32-ray vertex gather (4 × the bounce
/// rays at the vertices, which the default gives only 2×: at these counts they are what the
/// display shows) without the fit, the near hits or the display refinement. Measured on the
/// Cornell box (one thread, whole process, against the 20 000 × 2048-path reference of
/// ../shared/FACTS.md; docs/performance.md): raw Gouraud error 0.0585 in 66 ms (0.0622 with
/// the default's 2×), where the default gets about 0.016 (of which that reference's noise is
/// 0.0147) and RenderPark's port needs 0.228 s for 0.07.
void applyDraftQuality(app::RefineJob& job) {
  job.solver.monteCarlo.rays = 20000;
  job.solver.monteCarlo.iterations = 4;
  job.solver.monteCarlo.averagingIterations = 0;
  job.solver.monteCarlo.raysPerLeaf = 16;
  job.vertexRays = 32;
  job.vertexBounceFactor = 4;
  job.vertexFit = 0;
  job.nearHitRadius = 0;
  job.displayShare = 0;
}

int runRefine(RefineArguments& args) {
  if (args.quality == "draft") applyDraftQuality(args.job);  // first: explicit options override it
  args.settings->applyTo(args.job);
  ProgressLine progressLine(!args.quiet);
  const app::RefineResult r = app::runJob(args.job, args.quiet ? app::JobCallbacks{} : consoleCallbacks(progressLine));
  progressLine.finish();
  if (args.quiet) return 0;

  const SolverStats& s = r.stats;
  const double solve = s.secondsTotal;
  const std::size_t displaySplits = r.displayRefine ? r.displayRefine->splits : 0;
  std::printf("%s: %llu leaves from %zu patches (%llu splits: %llu by the solver, %zu by the display refinement)\n",
              r.sceneName.c_str(), static_cast<unsigned long long>(s.leaves), r.patches,
              static_cast<unsigned long long>(s.splits + displaySplits), static_cast<unsigned long long>(s.splits),
              displaySplits);
  std::printf("  radiosity rays %llu, oracle evaluations %llu, oracle shadow rays %llu, iterations %d\n",
              static_cast<unsigned long long>(s.radiosityRays), static_cast<unsigned long long>(s.oracleEvaluations),
              static_cast<unsigned long long>(s.oracleShadowRays), s.iterations);
  std::printf("  time: read %.3f s, build %.3f s, solve %.3f s (trace %.3f, oracle %.3f, refine %.3f), write %.3f s\n",
              r.seconds.read, r.seconds.build, solve, s.secondsTrace, s.secondsOracle, s.secondsRefine, r.seconds.write);
  if (s.links > 0)  // gathering: no radiosity rays, links instead
    std::printf("  %llu links; %.0f bytes per leaf\n", static_cast<unsigned long long>(s.links), s.bytesPerLeaf);
  else
    std::printf("  %.2f M radiosity rays/s over the solve; %.0f bytes per leaf\n",
                solve > 0 ? static_cast<double>(s.radiosityRays) / solve * 1e-6 : 0.0, s.bytesPerLeaf);
  std::printf("  display: exposure %.4g, tonemap %s, clipped non-emitter area %.2f %%\n", r.exposure,
              std::string(toneCurveName(r.job.tonemap)).c_str(), 100 * r.clippedAreaFraction);
  std::printf("  shape: %.1f %% of the area (%.1f %% of the faces) in faces of aspect ratio above %g\n",
              100 * r.aspect.areaShare(), 100 * r.aspect.faceShare(), r.aspect.bound);
  if (r.faceBudget)
    std::printf("  face budget %zu: %zu faces; the solver's eps %.6g gives %zu of its %zu (%zu trial solves, %.3f s)\n",
                r.faceBudget->target, r.faceBudget->faces, r.faceBudget->epsilon, r.faceBudget->solverFaces,
                r.faceBudget->solverTarget, r.faceBudget->trials.size(), r.faceBudget->seconds);
  if (r.displayRefine) {
    std::printf("  display refinement: %zu splits in %d rounds, %.2f M gather rays (vertices %.2f M, test points %.2f M, "
                "fit points %.2f M), %.3f s\n",
                r.displayRefine->splits, r.displayRefine->rounds, static_cast<double>(r.displayRefine->rays) * 1e-6,
                static_cast<double>(r.displayRefine->vertexRays) * 1e-6,
                static_cast<double>(r.displayRefine->testPointRays) * 1e-6,
                static_cast<double>(r.displayRefine->fitPointRays) * 1e-6, r.displayRefine->seconds);
    if (r.displayRefine->testPointsAtVertices > 0 || r.displayRefine->testPointsShared > 0)
      std::printf("    of its %zu test points, %zu were T-vertices already gathered and %zu midpoints another leaf"
                  " gathered (read, no rays)\n",
                  r.displayRefine->testPoints, r.displayRefine->testPointsAtVertices, r.displayRefine->testPointsShared);
    if (r.displayRefine->verticesInterpolated > 0 || r.displayRefine->fitFacesReusing > 0)
      std::printf("    irradiance caching: %zu of %zu vertices and the fit points of %zu of %zu faces took their neighbours'\n"
                  "    indirect light (--indirect-reuse)\n",
                  r.displayRefine->verticesInterpolated, r.displayRefine->vertices, r.displayRefine->fitFacesReusing,
                  r.displayRefine->fitFaces);
    // Say why a face budget was not spent: asked for N faces, the user would otherwise guess.
    if (r.displayRefine->stop == DisplayRefineStop::NoneMeasurable)
      std::printf("    stopped before its budget: no leaf's display error is above the gather's noise%s\n",
                  r.faceBudget ? " (more faces would model noise, not light)" : "");
  }
  if (r.vertexGather)
    std::printf("  vertex gather: %.2f M rays, %.3f s\n", static_cast<double>(r.vertexGather->rays) * 1e-6,
                r.vertexGather->seconds);
  // Every ray and second of the run, in one line (app::RunCost).
  const app::RunCost c = app::runCost(r);
  std::printf("  cost: %.2f M rays (solve %.2f M, oracle %.2f M, face-budget trials %.2f M, display pass %.2f M) in %.3f s\n"
              "    (read %.3f, build %.3f, solve %.3f, trials %.3f, display pass %.3f, output %.3f)\n",
              static_cast<double>(c.totalRays()) * 1e-6, static_cast<double>(c.radiosityRays) * 1e-6,
              static_cast<double>(c.oracleRays) * 1e-6, static_cast<double>(c.searchRays) * 1e-6,
              static_cast<double>(c.gatherRays()) * 1e-6, c.totalSeconds, c.readSeconds, c.buildSeconds, c.solveSeconds,
              c.searchSeconds, c.displaySeconds, c.outputSeconds);
  if (r.error)
    std::printf(
        "  error vs reference (rel. L2 of luminance): flat %.4f, gouraud %.4f (%.4f without the reference's noise);\n"
        "    reference noise %.4f%s\n",
        r.error->error.flat.relativeL2Luminance, r.error->error.gouraud.relativeL2Luminance,
        app::noiseCorrected(r.error->error.gouraud, r.error->error.referenceNoise), r.error->error.referenceNoise,
        r.job.measureError ? "" : " (the cached reference; --reference to always measure)");
  if (r.error && !r.error->surfaces.empty()) {
    // The surface furthest off, displayed and as the flat faces store it (the solver's values,
    // or with the vertex gather the displayed means): a surface uniformly too dark is a
    // transport error the L2 figure above mixes with everything else. Relative differences
    // rank only surfaces whose reference is above 1 % of the scene's mean: below, the
    // reference is nearly 0 (a face in a closed gap) and any light on it reads as +100 000 %;
    // the largest difference in units of the mean says what those hold. Emitters are left out (their
    // own E, known exactly, is most of what they show).
    double area = 0, weighted = 0;
    for (const SurfaceMean& m : r.error->surfaces) {
      if (m.emitter) continue;
      area += m.area;
      weighted += m.area * m.reference.luminance();
    }
    const double mean = area > 0 ? weighted / area : 0;
    const SurfaceMean* displayed = nullptr;
    const SurfaceMean* solved = nullptr;
    const SurfaceMean* widest = nullptr;
    auto differenceOf = [](const SurfaceMean& m) {
      return (m.displayed ? m.displayed->luminance() : m.solution.luminance()) - m.reference.luminance();
    };
    for (const SurfaceMean& m : r.error->surfaces) {
      if (m.emitter) continue;
      if (!widest || std::abs(differenceOf(m)) > std::abs(differenceOf(*widest))) widest = &m;
      if (!(m.reference.luminance() > 0.01 * mean)) continue;
      if (m.displayed && (!displayed || std::abs(m.displayedRelativeDifference) > std::abs(displayed->displayedRelativeDifference)))
        displayed = &m;
      if (!solved || std::abs(m.relativeDifference) > std::abs(solved->relativeDifference)) solved = &m;
    }
    if (displayed)
      std::printf("    per surface (of those above 1 %% of the mean), furthest from the reference: displayed %+.1f %% (%s),"
                  " flat faces %+.1f %% (%s)\n",
                  100 * displayed->displayedRelativeDifference, displayed->name.c_str(), 100 * solved->relativeDifference,
                  solved->name.c_str());
    if (widest && mean > 0)
      std::printf("    largest difference: %s %+.3f of the mean radiosity (%s: %.4g against the reference's %.4g)\n",
                  widest->displayed ? "displayed" : "flat faces", differenceOf(*widest) / mean, widest->name.c_str(),
                  widest->displayed ? widest->displayed->luminance() : widest->solution.luminance(),
                  widest->reference.luminance());
  }
  if (r.lightmap)
    std::printf("  lightmap %dx%d, texel size %g, %zu charts: %.3f s\n", r.lightmap->width, r.lightmap->height,
                r.lightmap->texelSize, r.lightmap->charts, r.lightmap->seconds);
  bool notMetres = false;
  for (const auto& out : r.units.outputs) {
    std::printf("  wrote %s (positions in %s)\n", out.file.c_str(), out.unit.c_str());
    notMetres = notMetres || out.unit != "m";
  }
  // Blender reads OBJ and PLY positions as metres: the Cornell box's millimetres arrive as a
  // 556 m box (docs/viewing.md). A glb is in metres unless --units scene keeps the scene's unit.
  if (notMetres)
    std::printf("  note: positions not in metres; Blender and other viewers that read metres show them at the wrong "
                "scale (--units m writes metres)\n");
  if (r.lightmap) std::printf("  wrote %s\n  wrote %s\n", r.lightmap->file.c_str(), r.lightmap->png.c_str());
  return 0;
}

}  // namespace

CommandRunner addRefineCommand(CLI::App& app) {
  auto args = std::make_shared<RefineArguments>();
  CLI::App* cmd =
      app.add_subcommand("refine",
                         "Solve the scene's radiosity, refining its surfaces with an oracle, and write the lit mesh.\n"
                         "SCENE is an OBJ file (with its MTL; Kd = reflectance, Ke = emitted radiance), a glTF 2.0\n"
                         "(.gltf/.glb), FBX, COLLADA (.dae), 3DS or PLY file (diffuse colour = reflectance, emissive\n"
                         "colour = emitted radiance), or a built-in scene name: cornell-box, cube-room, ...");
  cmd->add_option("SCENE", args->job.scene, "scene file (.obj .gltf .glb .fbx .dae .3ds .ply) or built-in scene name")
      ->required();
  cmd->add_option("-o,--output", args->job.outputs,
                  "Output mesh; format from the extension: .ply (binary, uchar colours +\n"
                  "linear float radiosity), .obj (v x y z r g b) or .glb (glTF 2.0\n"
                  "binary: crack-free triangles, linear vertex colours, unlit material).\n"
                  "Repeat for several.")
      ->required();
  args->job.measureErrorIfCached = true;
  cmd->add_option("--quality", args->quality,
                  "Preset: default, or draft for a coarse answer fast (--rays 20000 --iterations 4 --average 0\n"
                  "--rays-per-leaf 16 --vertex-rays 32 --vertex-bounce-factor 4 --vertex-fit 0 --near-hit-radius 0\n"
                  "--display-share 0;"
                  " the Cornell box on one thread in 0.07 s, raw error 0.06 where the default gets 0.016,\n"
                  "both against a 2048-path reference). Options given beside it override its values")
      ->check(CLI::IsMember({"default", "draft"}))
      ->default_str("default");
  args->settings = std::make_unique<SettingOptions>();
  args->settings->add(cmd, {"solver",        "oracle",      "eps",           "samples",     "rays",    "iterations", "average",
                            "rays_per_leaf", "min_area",    "max_depth",     "seed",        "threads", "exposure",   "tonemap",
                            "max_faces",     "triangulate", "simplify",      "scene_units", "units",   "emission",   "sky",
                            "sky_rays",      "vertex_rays", "near_hit_radius", "vertex_fit", "vertex_precision", "vertex_error", "fit_rays", "vertex_bounce_factor", "indirect_reuse", "display_share", "contact_cuts"});
  cmd->add_option("--lightmap", args->job.lightmap,
                  "Also bake a lightmap atlas (linear EXR, one chart per patch) and its display PNG beside it (sRGB,\n"
                  "exposure and tone curve baked in); each -o X.obj then writes lightmap UVs (vt) and X.mtl with\n"
                  "map_Kd naming the PNG, and a .glb embeds the PNG as its texture");
  args->settings->add(cmd, {"texel_size", "lightmap_float"});
  cmd->add_option("--report", args->job.report, "Write a JSON report (settings, counts, times) to this file");
  cmd->add_flag("--reference", args->job.measureError,
                "Measure the mesh against a path-traced reference (computed once per scene, cached;\n"
                "see `radmesh reference`): relative L2 of luminance for flat and Gouraud shading. Without it,\n"
                "the error is still reported when that reference is already cached");
  args->settings->add(cmd, {"reference_probes", "reference_paths", "discretisation_lines"});
  cmd->add_option("--reference-cache", args->job.referenceCache,
                  "Reference cache directory (default: $RADMESH_CACHE_DIR, $XDG_CACHE_HOME/radmesh or ~/.cache/radmesh)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args] { return runRefine(*args); };
}

}  // namespace radmesh::cli
