// `radmesh render`: a refined mesh (PLY from refine, or a scene refined on the spot) ray cast to PNG.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "app/scene_lookup.h"
#include "commands.h"
#include "console.h"
#include "core/error.h"
#include "io/ply_reader.h"
#include "render/image_metrics.h"
#include "render/png_writer.h"
#include "render/reference_image.h"
#include "render/render.h"
#include "scene/scene_reader.h"
#include "setting_options.h"
#include "terminal.h"
#include "visibility/visibility.h"

namespace radmesh::cli {

namespace {

namespace fs = std::filesystem;

struct RenderArguments {
  std::string input;  ///< .ply from refine, or a scene
  std::string output;
  int view = 0;
  int width = 512, height = 512;
  std::string mode = "both";
  std::vector<double> camera;  ///< 10 numbers, or empty
  std::string cameraScene;     ///< --scene: take the camera from this scene
  int supersample = 2;
  bool reference = false;     ///< add the path-traced truth and the difference
  int referencePaths = 256;   ///< paths per pixel of the truth
  app::RefineJob job;         ///< refine settings for a scene input
  SettingOptions shared;      ///< exposure, tonemap, threads: for either input
  SettingOptions refineOnly;  ///< refine settings: a SCENE input only
  bool quiet = false;
};

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

Camera cameraFromNumbers(const std::vector<double>& v) {
  Camera c;
  c.position = {v[0], v[1], v[2]};
  const Vec3 direction(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
  for (double x : v)
    if (!std::isfinite(x)) throw UsageError("--camera: every value must be finite");
  if (direction.norm() == 0) throw UsageError("--camera: the view direction (values 4-6) is zero");
  if (up.norm() == 0) throw UsageError("--camera: the up vector (values 7-9) is zero");
  c.direction = direction.normalized();
  c.up = up.normalized();
  if (std::fabs(c.direction.dot(c.up)) > 0.9999) throw UsageError("--camera: the up vector is parallel to the view direction");
  if (!(v[9] > 0 && v[9] < 180)) throw UsageError("--camera: the vertical field of view (value 10) must be in (0, 180) degrees");
  c.verticalFovDegrees = v[9];
  return c;
}

/// The scene's camera number `view` (its `# radmesh camera` lines, in file order). lighting:
/// what lights the scene (reading refuses an unlit one).
Camera sceneCamera(const std::string& sceneArgument, int view, const SceneLighting& lighting) {
  const fs::path path = app::resolveScene(sceneArgument);
  const Scene scene = readScene(path, lighting);
  if (scene.cameras.empty())
    throw InputError(path.string(), 0,
                     "the scene has no camera (an OBJ's '# radmesh camera' line, a glTF/FBX/COLLADA perspective camera); give "
                     "--camera px py pz dx dy dz ux uy uz fov");
  if (view < 0 || static_cast<std::size_t>(view) >= scene.cameras.size())
    throw InputError(path.string(), 0,
                     "--view " + std::to_string(view) + ": the scene has " + std::to_string(scene.cameras.size()) +
                         " camera(s), numbered from 0");
  // In the file's coordinates, where a PLY's positions and a --camera's are.
  Camera camera = scene.cameras[static_cast<std::size_t>(view)];
  camera.position += scene.origin;
  return camera;
}

int runRender(RenderArguments& args) {
  if (lower(fs::path(args.output).extension().string()) != ".png")
    throw UsageError("-o '" + args.output + "': render writes PNG images; give a name ending in .png");
  const bool isPly = lower(fs::path(args.input).extension().string()) == ".ply";
  args.shared.applyTo(args.job);
  args.refineOnly.applyTo(args.job);
  if (isPly) {
    for (const auto& flag : args.refineOnly.givenFlags()) {
      // The light the scene is traced under, for a PLY's truth (--reference --scene).
      if (args.reference && (flag == "--emission" || flag == "--sky")) continue;
      throw UsageError(flag + " applies to a SCENE input (which is refined first), not to a PLY mesh" +
                       (flag == "--emission" || flag == "--sky" ? std::string(" (or to its --reference)") : std::string()));
    }
    if (args.reference && args.cameraScene.empty())
      throw UsageError("--reference path traces the scene itself: for a PLY input give the scene with --scene");
  } else if (!args.cameraScene.empty()) {
    throw UsageError("--scene gives the camera for a PLY input; a SCENE input has its own cameras");
  }

  // The camera first: a bad --view should fail before a (possibly long) solve.
  Camera camera;
  if (!args.camera.empty()) {
    camera = cameraFromNumbers(args.camera);
  } else if (isPly) {
    if (args.cameraScene.empty())
      throw UsageError("a PLY mesh has no camera: give --camera px py pz dx dy dz ux uy uz fov, or --scene SCENE for its camera");
    // The scene is read only for its cameras, so whether it is lit does not matter: a sky keeps
    // a model without emitters (refined with --sky) from being refused here.
    SceneLighting camerasOnly;
    camerasOnly.sky = Rgb::grey(1);
    camera = sceneCamera(args.cameraScene, args.view, camerasOnly);
  } else {
    camera = sceneCamera(args.input, args.view, args.job.lighting);
  }

  ProgressLine progressLine(!args.quiet);
  RenderMesh mesh;
  if (isPly) {
    PlyMesh ply = readPly(args.input);
    mesh = {std::move(ply.mesh), std::move(ply.faceColour), {}};
    if (args.job.exposure > 0) {
      mesh.display.exposure = args.job.exposure;
    } else if (ply.exposure) {
      mesh.display.exposure = *ply.exposure;  // the exposure the PLY's 8-bit colours were made with
    } else {
      mesh.display = DisplayMapping::automatic(mesh.mesh.faceRadiosity, {});
    }
    // The Gouraud image should match the file's own colours: its recorded curve unless
    // --tonemap says otherwise; a PLY from before tone curves was clipped.
    if (args.shared.option("tonemap")->count() > 0)
      mesh.display.curve = args.job.tonemap;
    else
      mesh.display.curve = ply.tonemap.value_or(ToneCurve::Clip);
  } else {
    // The scene is refined in memory: the polygons and the exposure come straight from the run.
    app::RefineJob job = args.job;
    job.scene = args.input;
    job.outputs.clear();
    app::RefineResult result =
        app::runJob(job, args.quiet ? app::JobCallbacks{} : consoleCallbacks(progressLine), {.keepPolygons = true});
    progressLine.finish();
    mesh.display.exposure = result.exposure;
    mesh.display.curve = job.tonemap;
    mesh.mesh = std::move(*result.polygons);
    for (Vec3& p : mesh.mesh.positions) p += result.sceneOrigin;  // the camera is in file coordinates
    mesh.faceColour.reserve(mesh.mesh.faceCount());
    for (const Rgb& b : mesh.mesh.faceRadiosity) mesh.faceColour.push_back(mesh.display.toSrgb8(b));
  }

  RenderOptions options;
  options.width = args.width;
  options.height = args.height;
  options.supersample = args.supersample;
  options.threads = args.job.solver.threads;
  // The panels, left to right: the mesh as --mode asks, then with --reference the truth and
  // the difference.
  std::vector<Image> panels;
  Image gouraud;
  if (args.mode == "both" || args.mode == "wireframe") {
    options.mode = RenderMode::Wireframe;
    panels.push_back(render(mesh, camera, options));
  }
  if (args.mode == "both" || args.mode == "gouraud" || args.reference) {
    options.mode = RenderMode::Gouraud;
    gouraud = render(mesh, camera, options);
    if (args.mode != "wireframe") panels.push_back(gouraud);
  }
  if (args.reference) {
    // The scene as read (not the refined mesh), lit as it was refined, seen through the same
    // pixels, through the same exposure and tone curve.
    const fs::path scenePath = app::resolveScene(isPly ? args.cameraScene : args.input);
    const Scene scene = readScene(scenePath, args.job.lighting);
    const Visibility visibility(scene);
    ReferenceImageOptions ro;
    ro.width = args.width;
    ro.height = args.height;
    ro.supersample = args.supersample;
    ro.pathsPerPixel = args.referencePaths;
    ro.seed = args.job.solver.seed;
    ro.threads = args.job.solver.threads;
    Camera sceneCamera = camera;
    sceneCamera.position -= scene.origin;  // the camera is in file coordinates, the scene is not
    if (!args.quiet) {
      std::printf("path tracing the truth: %dx%d pixels, %d paths each...\n", args.width, args.height, args.referencePaths);
      std::fflush(stdout);
    }
    const ReferenceImage traced = traceReferenceImage(scene, visibility, sceneCamera, ro);
    const Image truth = toImage(traced, mesh.display);
    const std::vector<std::array<double, 3>> noise = pixelNoiseLevels(traced, mesh.display);
    // The difference, 4× |Gouraud − truth| per channel: a 10-level error shows as 40.
    Image difference(args.width, args.height);
    for (std::size_t i = 0; i < difference.rgb.size(); ++i)
      difference.rgb[i] = static_cast<std::uint8_t>(std::min(255, 4 * std::abs(int{gouraud.rgb[i]} - int{truth.rgb[i]})));
    panels.push_back(truth);
    panels.push_back(difference);
    double meanNoise = 0;
    for (const auto& n : noise) meanNoise += (n[0] + n[1] + n[2]) / 3;
    meanNoise /= static_cast<double>(std::max<std::size_t>(1, noise.size()));
    if (!args.quiet)
      std::printf("Gouraud vs the path-traced truth (8-bit levels): mean |difference| %.2f, RMS without the truth's noise %.2f, "
                  "SSIM %.4f; the truth's own noise %.2f levels (%d paths/pixel, %.1f s, %llu rays)\n",
                  meanAbsoluteDifference(gouraud, truth), noiseCorrectedRmsDifference(gouraud, truth, noise), ssim(gouraud, truth),
                  meanNoise, args.referencePaths, traced.seconds, static_cast<unsigned long long>(traced.rays));
  }
  Image image(args.width * static_cast<int>(panels.size()), args.height);
  const std::size_t row = static_cast<std::size_t>(args.width) * 3;
  for (std::size_t k = 0; k < panels.size(); ++k)
    for (int y = 0; y < args.height; ++y) {
      const std::size_t at = static_cast<std::size_t>(y) * row;
      std::copy_n(panels[k].rgb.begin() + static_cast<std::ptrdiff_t>(at), row,
                  image.rgb.begin() + static_cast<std::ptrdiff_t>(at * panels.size() + k * row));
    }
  const fs::path output(args.output);
  if (output.has_parent_path()) fs::create_directories(output.parent_path());
  writePng(output, image);
  if (!args.quiet)
    std::printf("rendered %zu faces (%s, %dx%d, exposure %g) -> wrote %s\n", mesh.mesh.faceCount(), args.mode.c_str(),
                image.width, image.height, mesh.display.exposure, args.output.c_str());
  return 0;
}

}  // namespace

CommandRunner addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* cmd =
      app.add_subcommand("render",
                         "Ray-cast a refined mesh to a PNG, as in the paper's figures: the mesh's leaf faces as a wireframe\n"
                         "(T-vertices included) over their flat colours, and the Gouraud-shaded radiosity. INPUT is a .ply\n"
                         "written by `radmesh refine` (camera from --camera or --scene), or a SCENE, refined first with the\n"
                         "refine settings below and seen from its own camera.");
  cmd->add_option("INPUT", args->input,
                  "PLY mesh from `radmesh refine`, or a scene file (.obj .gltf .glb .fbx .dae .3ds) / built-in scene name")
      ->required();
  cmd->add_option("-o,--output", args->output, "PNG image to write")->required();
  cmd->add_option("--mode", args->mode, "wireframe (flat colours + edges), gouraud, or both side by side (2W x H)")
      ->check(CLI::IsMember({"wireframe", "gouraud", "both"}))
      ->capture_default_str();
  cmd->add_option("--view", args->view,
                  "Which of the scene's cameras (from 0: its '# radmesh camera' lines, or a glTF/FBX/COLLADA file's cameras, in "
                  "file order)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Image width in pixels (per view)")->check(CLI::Range(1, 16384))->capture_default_str();
  cmd->add_option("--height", args->height, "Image height in pixels")->check(CLI::Range(1, 16384))->capture_default_str();
  cmd->add_option("--camera", args->camera, "Camera: position, view direction, up, vertical field of view in degrees")
      ->expected(10)
      ->type_name("PX PY PZ DX DY DZ UX UY UZ FOV");
  cmd->add_option("--scene", args->cameraScene, "For a PLY input: use this scene's camera (--view picks which)");
  cmd->add_option("--supersample", args->supersample, "n x n rays per pixel (smooth lines)")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_flag("--reference", args->reference,
                "Also path trace the scene itself from the same camera (the truth; a PLY input needs --scene) and add two\n"
                "panels: the truth and 4 x |Gouraud - truth|. Prints the Gouraud image's mean absolute difference, its RMS\n"
                "difference with the truth's own noise removed, and SSIM, all against the truth");
  cmd->add_option("--reference-paths", args->referencePaths,
                  "Paths per pixel of the --reference image (its noise falls as 1/sqrt of this; cost grows with it)")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  // Display settings for either input; refine settings for a SCENE input only, with the same
  // meaning, defaults and checks as `radmesh refine`.
  args->shared.add(cmd, {"exposure", "tonemap", "threads"});
  args->refineOnly.add(
      cmd,
      {"solver", "oracle", "eps", "samples", "rays", "iterations", "average", "rays_per_leaf", "min_area", "max_depth", "seed",
       "max_faces", "emission", "sky", "sky_rays", "vertex_rays", "near_hit_radius", "vertex_fit", "vertex_precision", "vertex_error", "fit_rays", "vertex_bounce_factor", "indirect_reuse", "display_share", "simplify", "contact_cuts"},
      "(SCENE input)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args] { return runRender(*args); };
}

}  // namespace radmesh::cli
