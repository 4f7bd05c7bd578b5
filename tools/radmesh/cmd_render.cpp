// `radmesh render`: a refined mesh (PLY from refine, or a scene refined on the spot) ray cast to PNG.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "count_notation.h"
#include "core/error.h"
#include "io/ply_reader.h"
#include "pipeline.h"
#include "render/png_writer.h"
#include "render/render.h"
#include "scene/obj_reader.h"
#include "scene_lookup.h"
#include "terminal.h"

namespace radmesh::cli {

namespace {

namespace fs = std::filesystem;

struct RenderArguments {
  std::string input;          ///< .ply from refine, or a scene
  std::string output;
  int view = 0;
  int width = 512, height = 512;
  std::string mode = "both";
  std::vector<double> camera;  ///< 10 numbers, or empty
  std::string cameraScene;     ///< --scene: take the camera from this scene
  int supersample = 2;
  RefineJob job;               ///< refine settings for a scene input
  std::vector<CLI::Option*> refineOnly;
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
    if (!std::isfinite(x)) throw std::invalid_argument("--camera: every value must be finite");
  if (direction.norm() == 0) throw std::invalid_argument("--camera: the view direction (values 4-6) is zero");
  if (up.norm() == 0) throw std::invalid_argument("--camera: the up vector (values 7-9) is zero");
  c.direction = direction.normalized();
  c.up = up.normalized();
  if (std::fabs(c.direction.dot(c.up)) > 0.9999) throw std::invalid_argument("--camera: the up vector is parallel to the view direction");
  if (!(v[9] > 0 && v[9] < 180)) throw std::invalid_argument("--camera: the vertical field of view (value 10) must be in (0, 180) degrees");
  c.verticalFovDegrees = v[9];
  return c;
}

/// The scene's camera number `view` (its `# radmesh camera` lines, in file order).
Camera sceneCamera(const std::string& sceneArgument, int view) {
  const fs::path path = resolveScene(sceneArgument);
  const Scene scene = readObj(path);
  if (scene.cameras.empty())
    throw InputError(path.string(), 0, "the scene has no '# radmesh camera' line; give --camera px py pz dx dy dz ux uy uz fov");
  if (view < 0 || static_cast<std::size_t>(view) >= scene.cameras.size())
    throw InputError(path.string(), 0,
                     "--view " + std::to_string(view) + ": the scene has " + std::to_string(scene.cameras.size()) +
                         " camera(s), numbered from 0");
  return scene.cameras[static_cast<std::size_t>(view)];
}

/// A private directory for the scene's intermediate PLY, removed with everything in it.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() / ("radmesh-render-" + std::to_string(::getpid()) + "-" + std::to_string(now));
    fs::create_directories(path_);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

int runRender(RenderArguments& args) {
  if (lower(fs::path(args.output).extension().string()) != ".png")
    throw std::invalid_argument("-o '" + args.output + "': render writes PNG images; give a name ending in .png");
  const bool isPly = lower(fs::path(args.input).extension().string()) == ".ply";
  if (isPly) {
    for (const CLI::Option* option : args.refineOnly)
      if (option->count() > 0)
        throw std::invalid_argument(option->get_name() + " applies to a SCENE input (which is refined first), not to a PLY mesh");
  } else if (!args.cameraScene.empty()) {
    throw std::invalid_argument("--scene gives the camera for a PLY input; a SCENE input has its own cameras");
  }

  // The camera first: a bad --view should fail before a (possibly long) solve.
  Camera camera;
  if (!args.camera.empty()) {
    camera = cameraFromNumbers(args.camera);
  } else if (isPly) {
    if (args.cameraScene.empty())
      throw std::invalid_argument("a PLY mesh has no camera: give --camera px py pz dx dy dz ux uy uz fov, or --scene SCENE for its camera");
    camera = sceneCamera(args.cameraScene, args.view);
  } else {
    camera = sceneCamera(args.input, args.view);
  }

  ProgressLine progressLine(!args.quiet);
  PlyMesh ply;
  if (isPly) {
    ply = readPly(args.input);
  } else {
    const TemporaryDirectory scratch;
    RefineJob job = args.job;
    job.scene = args.input;
    job.outputs = {(scratch.path() / "mesh.ply").string()};
    runJob(job, args.quiet ? JobCallbacks{} : consoleCallbacks(progressLine));
    progressLine.finish();
    ply = readPly(job.outputs.front());
  }

  RenderMesh mesh{std::move(ply.mesh), std::move(ply.faceColour), {}};
  if (args.job.exposure > 0) {
    mesh.display.exposure = args.job.exposure;
  } else if (ply.exposure) {
    mesh.display.exposure = *ply.exposure;  // the exposure the PLY's 8-bit colours were made with
  } else {
    mesh.display = DisplayMapping::automatic(mesh.mesh.faceRadiosity, {});
  }

  RenderOptions options;
  options.width = args.width;
  options.height = args.height;
  options.supersample = args.supersample;
  options.threads = args.job.solver.threads;
  Image image;
  if (args.mode == "both") {
    // The paper's figure pair: wireframe over flat colours on the left, Gouraud on the right.
    options.mode = RenderMode::Wireframe;
    const Image left = render(mesh, camera, options);
    options.mode = RenderMode::Gouraud;
    const Image right = render(mesh, camera, options);
    image = Image(2 * args.width, args.height);
    const std::size_t row = static_cast<std::size_t>(args.width) * 3;
    for (int y = 0; y < args.height; ++y) {
      const std::size_t at = static_cast<std::size_t>(y) * row;
      std::copy_n(left.rgb.begin() + static_cast<std::ptrdiff_t>(at), row, image.rgb.begin() + static_cast<std::ptrdiff_t>(2 * at));
      std::copy_n(right.rgb.begin() + static_cast<std::ptrdiff_t>(at), row, image.rgb.begin() + static_cast<std::ptrdiff_t>(2 * at + row));
    }
  } else {
    options.mode = args.mode == "wireframe" ? RenderMode::Wireframe : RenderMode::Gouraud;
    image = render(mesh, camera, options);
  }
  const fs::path output(args.output);
  if (output.has_parent_path()) fs::create_directories(output.parent_path());
  writePng(output, image);
  if (!args.quiet)
    std::printf("rendered %zu faces (%s, %dx%d, exposure %g) -> wrote %s\n", mesh.mesh.faceCount(), args.mode.c_str(), image.width,
                image.height, mesh.display.exposure, args.output.c_str());
  return 0;
}

}  // namespace

CommandRunner addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Ray-cast a refined mesh to a PNG, as in the paper's figures: the mesh's leaf faces as a wireframe\n"
      "(T-vertices included) over their flat colours, and the Gouraud-shaded radiosity. INPUT is a .ply\n"
      "written by `radmesh refine` (camera from --camera or --scene), or a SCENE, refined first with the\n"
      "refine settings below and seen from its own camera.");
  cmd->add_option("INPUT", args->input, "PLY mesh from `radmesh refine`, or an OBJ file / built-in scene name")->required();
  cmd->add_option("-o,--output", args->output, "PNG image to write")->required();
  cmd->add_option("--mode", args->mode, "wireframe (flat colours + edges), gouraud, or both side by side (2W x H)")
      ->check(CLI::IsMember({"wireframe", "gouraud", "both"}))
      ->capture_default_str();
  cmd->add_option("--view", args->view, "Which of the scene's '# radmesh camera' lines (from 0)")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--width", args->width, "Image width in pixels (per view)")->check(CLI::Range(1, 16384))->capture_default_str();
  cmd->add_option("--height", args->height, "Image height in pixels")->check(CLI::Range(1, 16384))->capture_default_str();
  cmd->add_option("--camera", args->camera, "Camera: position, view direction, up, vertical field of view in degrees")
      ->expected(10)
      ->type_name("PX PY PZ DX DY DZ UX UY UZ FOV");
  cmd->add_option("--scene", args->cameraScene, "For a PLY input: use this scene's camera (--view picks which)");
  cmd->add_option("--supersample", args->supersample, "n x n rays per pixel (smooth lines)")->check(CLI::Range(1, 8))->capture_default_str();
  cmd->add_option("--exposure", args->job.exposure,
                  "Display exposure (0: the PLY's own, or refine's automatic one for a SCENE)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--threads", args->job.solver.threads, "Worker threads for solving and rendering (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  // Refine settings (SCENE input only); the same meaning and defaults as `radmesh refine`.
  auto& only = args->refineOnly;
  only.push_back(cmd->add_option("--oracle", args->job.oracle, "Refinement oracle: power, smooth or mi")
                     ->check(CLI::IsMember({"power", "smooth", "mi"}))
                     ->capture_default_str());
  only.push_back(cmd->add_option("--eps", args->job.epsilon, "Refinement threshold (see refine --help)"));
  only.push_back(cmd->add_option("--samples", args->job.solver.kernelSamples, "Kernel samples per oracle evaluation")->capture_default_str());
  only.push_back(cmd->add_option("--rays", args->job.solver.monteCarlo.rays, "Radiosity rays of the first iteration")->transform(expandCountNotation)
                     ->check(CLI::NonNegativeNumber)
                     ->capture_default_str());
  only.push_back(cmd->add_option("--iterations", args->job.solver.monteCarlo.iterations, "Most incremental iterations")->capture_default_str());
  only.push_back(cmd->add_option("--average", args->job.solver.monteCarlo.averagingIterations, "Averaged Jacobi iterations")->capture_default_str());
  only.push_back(cmd->add_option("--min-area", args->job.solver.minArea, "Smallest element area, relative")->capture_default_str());
  only.push_back(cmd->add_option("--max-depth", args->job.solver.maxDepth, "Deepest quadtree level")->capture_default_str());
  only.push_back(cmd->add_option("--seed", args->job.solver.seed, "Random seed")->check(CLI::NonNegativeNumber)->capture_default_str());
  only.push_back(cmd->add_option("--max-faces", args->job.maxFaces, "Face budget (see refine --help)")->transform(expandCountNotation)->check(CLI::PositiveNumber));
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  return [args] { return runRender(*args); };
}

}  // namespace radmesh::cli
