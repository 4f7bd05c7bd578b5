// `radmesh reference`: path-traced reference radiosity at stratified probes, cached by content.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/pipeline.h"
#include "app/scene_lookup.h"
#include "commands.h"
#include "core/atomic_file.h"
#include "eval/reference_cache.h"
#include "setting_options.h"
#include "visibility/visibility.h"

namespace radmesh::cli {

namespace {

struct ReferenceArguments {
  std::string scene;
  std::string output;  ///< optional CSV of the probes
  std::string cache;
  ReferenceOptions options;
  bool quiet = false;
  SettingOptions settings;  ///< probes, paths and threads, checked by the settings schema
};

int runReference(ReferenceArguments& args) {
  app::RefineJob job;
  job.reference = args.options;
  job.solver.threads = args.options.threads;
  args.settings.applyTo(job);
  args.options = job.reference;
  args.options.threads = job.solver.threads;  // the run's threads: the reference's too
  const std::filesystem::path scenePath = app::resolveScene(args.scene);
  // The same patches as `refine` of this scene meshes, so its run finds this reference.
  app::PreparedScene prepared = app::readPreparedScene(scenePath, job.lighting, job.contactCuts);
  const Scene& scene = prepared.scene;
  const app::ScenePreparation& preparation = prepared.preparation;
  if (!args.quiet && !preparation.summary().empty()) std::fprintf(stderr, "radmesh: %s\n", preparation.summary().c_str());
  const Visibility visibility(scene);
  const std::filesystem::path cache = args.cache.empty() ? defaultCacheDirectory() : std::filesystem::path(args.cache);
  if (!args.quiet)
    std::fprintf(stderr, "radmesh: reference %s: %d probes (>= %d per patch), %s paths each, seed %llu, cache %s\n",
                 scenePath.string().c_str(), args.options.probes, args.options.minProbesPerPatch,
                 args.options.pathsPerProbe > 0 ? std::to_string(args.options.pathsPerProbe).c_str() : "automatic",
                 static_cast<unsigned long long>(args.options.seed), cache.string().c_str());
  bool cached = false;
  const Reference ref = cachedReference(scene, visibility, args.options, cache, cached);
  double noise = 0, norm = 0;
  for (std::size_t k = 0; k < ref.probes.size(); ++k) {
    noise += ref.probes[k].area * ref.standardError[k].luminance() * ref.standardError[k].luminance();
    norm += ref.probes[k].area * ref.radiosity[k].luminance() * ref.radiosity[k].luminance();
  }
  if (!args.output.empty()) {
    AtomicFile file(args.output, false);
    file.stream() << "patch,x,y,z,area,r,g,b,se_r,se_g,se_b\n";
    file.stream().precision(9);
    for (std::size_t k = 0; k < ref.probes.size(); ++k) {
      const Probe& p = ref.probes[k];
      file.stream() << p.patch << ',' << p.point.x() << ',' << p.point.y() << ',' << p.point.z() << ',' << p.area << ','
                    << ref.radiosity[k].r << ',' << ref.radiosity[k].g << ',' << ref.radiosity[k].b << ','
                    << ref.standardError[k].r << ',' << ref.standardError[k].g << ',' << ref.standardError[k].b << '\n';
    }
    file.commit();
  }
  if (!args.quiet) {
    std::printf("%s: reference of %zu probes x %d paths, %s in %.2f s (%llu rays)\n", scene.name.c_str(), ref.probes.size(),
                resolvedPathsPerProbe(args.options, ref.probes.size()), cached ? "from the cache, computed" : "computed",
                ref.seconds, static_cast<unsigned long long>(ref.rays));
    std::printf("  relative noise (area-weighted standard error / radiosity, luminance): %.4f\n",
                norm > 0 ? std::sqrt(noise / norm) : 0.0);
    if (!args.output.empty()) std::printf("  wrote %s\n", args.output.c_str());
  }
  return 0;
}

}  // namespace

CommandRunner addReferenceCommand(CLI::App& app) {
  auto args = std::make_shared<ReferenceArguments>();
  CLI::App* cmd =
      app.add_subcommand("reference",
                         "Path-trace reference radiosity at stratified probe points on every surface (independent of any\n"
                         "mesh; diffuse random walk with next-event estimation and MIS), with each probe's standard error.\n"
                         "Cached by the scene's content and these settings; `refine --reference` uses the same cache.");
  cmd->add_option("SCENE", args->scene, "scene file (.obj .gltf .glb .fbx .dae .3ds .ply) or built-in scene name")->required();
  cmd->add_option("-o,--output", args->output, "Also write the probes as CSV (patch,x,y,z,area,r,g,b,se_r,se_g,se_b)");
  args->settings.addAlias(cmd, "reference_probes", "--probes");
  cmd->add_option("--min-per-patch", args->options.minProbesPerPatch, "At least this many probes on every patch")
      ->check(CLI::Range(1, 1'000'000))
      ->capture_default_str();
  args->settings.addAlias(cmd, "reference_paths", "--paths");
  cmd->add_option("--seed", args->options.seed, "Random seed of the reference's paths")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  args->settings.add(cmd, {"threads", "emission", "sky", "contact_cuts"});
  cmd->add_option("--cache-dir", args->cache,
                  "Cache directory (default: $RADMESH_CACHE_DIR, $XDG_CACHE_HOME/radmesh or ~/.cache/radmesh)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args] { return runReference(*args); };
}

}  // namespace radmesh::cli
