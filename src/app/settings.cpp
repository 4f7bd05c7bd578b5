// The settings schema (see settings.h): the table, value checks and text parsing.
#include "app/settings.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

#include "app/count_notation.h"
#include "app/pipeline.h"
#include "core/error.h"
#include "oracle/oracle.h"
#include "scene/lighting.h"
#include "solver/options.h"

namespace radmesh::app {

using nlohmann::json;

std::vector<std::string> commaItems(std::string_view text) {
  std::vector<std::string> items;
  while (true) {
    const std::size_t comma = text.find(',');
    items.emplace_back(text.substr(0, comma));
    if (comma == std::string_view::npos) return items;
    text.remove_prefix(comma + 1);
  }
}

namespace {

constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// %g without its exponent padding, as people write numbers: 1e10, 1e-8, 0.5.
std::string shortNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  std::string s = text;
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::size_t digits = e + 1;
    if (digits < s.size() && s[digits] == '+')
      s.erase(digits, 1);
    else if (digits < s.size() && s[digits] == '-')
      ++digits;
    while (digits + 1 < s.size() && s[digits] == '0') s.erase(digits, 1);
  }
  return s;
}

std::vector<std::string> namesOf(std::span<const std::string_view> names) { return {names.begin(), names.end()}; }
std::vector<std::string> oracleChoices() { return namesOf(oracleNames()); }
std::vector<std::string> solverChoices() { return namesOf(solverNames()); }
std::vector<std::string> toneCurveChoices() { return namesOf(toneCurveNames()); }
std::vector<std::string> unitNames() {
  std::vector<std::string> names;
  for (const LengthUnit& u : lengthUnits()) names.emplace_back(u.name);
  return names;
}
std::vector<std::string> sceneUnitChoices() {
  std::vector<std::string> names{"auto"};
  for (auto& n : unitNames()) names.push_back(n);
  return names;
}
std::vector<std::string> outputUnitChoices() {
  std::vector<std::string> names{"auto", "scene"};
  for (auto& n : unitNames()) names.push_back(n);
  return names;
}
std::vector<std::string> formatChoices() {
  std::vector<std::string> names;
  for (const auto& ext : supportedOutputExtensions()) names.push_back(ext.substr(1));
  return names;
}

/// eps's default: the oracle's own, from each oracle's defaultEpsilon.
std::string oracleDefaults() {
  std::string text = "the oracle's:";
  // Appended piece by piece: GCC 12 gives a false -Wrestrict warning on " " + std::string&& here.
  for (auto name : oracleNames()) {
    text += ' ';
    text += name;
    text += ' ';
    text += shortNumber(defaultEpsilon(*oracleFromName(name)));
  }
  return text;
}

json optionalJson(const auto& value) { return value ? json(*value) : json(nullptr); }

json colourJson(const Rgb& c) { return json::array({c.r, c.g, c.b}); }
/// A checked Colour value (always three numbers after checkedValue) as an Rgb.
Rgb colourOf(const json& v) { return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}; }

json emissionJson(const RefineJob& j) {
  json out = json::object();
  for (const EmissionOverride& o : j.lighting.emission) out[o.material] = colourJson(o.radiance);
  return out;
}
void setEmission(RefineJob& j, const json& v) {
  j.lighting.emission.clear();
  for (const auto& [name, colour] : v.items()) j.lighting.emission.push_back({name, colourOf(colour)});
}

// The table. Ranges are the solver's (validate() in solver/) and the reference's; help is the
// command line's. A new setting is one entry here plus the code that uses its value.
const Setting kSettings[] = {
    {.key = "oracle",
     .flag = "--oracle",
     .type = SettingType::Choice,
     .help = "Refinement oracle: power (eq. 1), smooth (eq. 2), mi (mutual information, eq. 15) or\n"
             "uniform (the baseline: every element split to at most eps of the scene area)",
     .choices = oracleChoices,
     .get = [](const RefineJob& j) { return json(std::string(oracleName(j.solver.oracle))); },
     // The value is checked (one of the choices) before set() is called.
     .set = [](RefineJob& j, const json& v) { j.solver.oracle = *oracleFromName(v.get<std::string>()); }},
    {.key = "solver",
     .flag = "--solver",
     .type = SettingType::Choice,
     .help = "Solver: hmc (hierarchical Monte Carlo) or gather (deterministic Hanrahan-style link\n"
             "refinement with Jacobi gathering; ignores rays, iterations, average, rays_per_leaf)",
     .choices = solverChoices,
     .get = [](const RefineJob& j) { return json(std::string(solverName(j.solverKind))); },
     .set = [](RefineJob& j, const json& v) { j.solverKind = *solverFromName(v.get<std::string>()); }},
    {.key = "eps",
     .flag = "--eps",
     .type = SettingType::Real,
     .min = 0,
     .max = kUnbounded,
     .minExclusive = true,
     .nullable = true,
     .nullMeaning = oracleDefaults,
     .help = "Refine when an interaction's error exceeds eps x the strongest emitter's power (mi, power)\n"
             "or radiosity (smooth); uniform: split elements larger than eps x the scene area",
     .get = [](const RefineJob& j) { return optionalJson(j.epsilon); },
     .set = [](RefineJob& j, const json& v) { j.epsilon = v.is_null() ? std::nullopt : std::optional(v.get<double>()); }},
    {.key = "samples",
     .flag = "--samples",
     .type = SettingType::Integer,
     .min = solver_limits::kMinKernelSamples,
     .max = solver_limits::kMaxKernelSamples,
     .help = "Kernel samples (shadow rays) per oracle evaluation (smooth, mi)",
     .get = [](const RefineJob& j) { return json(j.solver.kernelSamples); },
     .set = [](RefineJob& j, const json& v) { j.solver.kernelSamples = v.get<int>(); }},
    {.key = "rays",
     .flag = "--rays",
     .type = SettingType::Count,
     .min = solver_limits::kMinRays,
     .max = solver_limits::kMaxRays,
     .help = "Radiosity rays of the first iteration, and of each averaged one at least; the incremental ones\n"
             "scale with the unshot power",
     .get = [](const RefineJob& j) { return json(j.solver.monteCarlo.rays); },
     .set = [](RefineJob& j, const json& v) { j.solver.monteCarlo.rays = v.get<std::uint64_t>(); }},
    {.key = "iterations",
     .flag = "--iterations",
     .type = SettingType::Integer,
     .min = solver_limits::kMinIterations,
     .max = solver_limits::kMaxIterations,
     .help = "Most incremental (unshot power) iterations",
     .get = [](const RefineJob& j) { return json(j.solver.monteCarlo.iterations); },
     .set = [](RefineJob& j, const json& v) { j.solver.monteCarlo.iterations = v.get<int>(); }},
    {.key = "average",
     .flag = "--average",
     .type = SettingType::Integer,
     .min = solver_limits::kMinAveragingIterations,
     .max = solver_limits::kMaxAveragingIterations,
     .help = "Regular Jacobi iterations averaged in after the incremental ones (lower noise)",
     .get = [](const RefineJob& j) { return json(j.solver.monteCarlo.averagingIterations); },
     .set = [](RefineJob& j, const json& v) { j.solver.monteCarlo.averagingIterations = v.get<int>(); }},
    {.key = "rays_per_leaf",
     .flag = "--rays-per-leaf",
     .type = SettingType::Count,
     .min = static_cast<double>(solver_limits::kMinRaysPerLeaf),
     .max = static_cast<double>(solver_limits::kMaxRaysPerLeaf),
     .help = "Rays per leaf, at least, in each averaged iteration (max(rays, this x leaves)), so a finer\n"
             "mesh is not a noisier one; 0: every averaged iteration shoots --rays (a fixed budget)",
     .get = [](const RefineJob& j) { return json(j.solver.monteCarlo.raysPerLeaf); },
     .set = [](RefineJob& j, const json& v) { j.solver.monteCarlo.raysPerLeaf = v.get<std::uint64_t>(); }},
    {.key = "min_area",
     .flag = "--min-area",
     .type = SettingType::Real,
     .min = solver_limits::kMinMinArea,
     .max = solver_limits::kMaxMinArea,
     .unit = "relative to the total scene area",
     .help = "Smallest element area: an element is split only if its children are at least this large",
     .get = [](const RefineJob& j) { return json(j.solver.minArea); },
     .set = [](RefineJob& j, const json& v) { j.solver.minArea = v.get<double>(); }},
    {.key = "max_depth",
     .flag = "--max-depth",
     .type = SettingType::Integer,
     .min = solver_limits::kMinMaxDepth,
     .max = solver_limits::kMaxMaxDepth,
     .help = "Deepest quadtree level below an input patch",
     .get = [](const RefineJob& j) { return json(j.solver.maxDepth); },
     .set = [](RefineJob& j, const json& v) { j.solver.maxDepth = v.get<int>(); }},
    {.key = "seed",
     .flag = "--seed",
     .type = SettingType::Count,
     .min = 0,
     .max = kUnbounded,
     .help = "Random seed; the same seed gives the same output for any thread count",
     .get = [](const RefineJob& j) { return json(j.solver.seed); },
     .set = [](RefineJob& j, const json& v) { j.solver.seed = v.get<std::uint64_t>(); }},
    {.key = "threads",
     .flag = "--threads",
     .type = SettingType::Integer,
     .min = solver_limits::kMinThreads,
     .max = solver_limits::kMaxThreads,
     .nullable = true,
     .nullMeaning = [] { return std::string("batch: max(1, cores / -j)"); },
     .help = "Worker threads (0: all cores; more than the cores run on the cores)",
     .get = [](const RefineJob& j) { return json(j.solver.threads); },
     .set = [](RefineJob& j, const json& v) { j.solver.threads = v.get<int>(); }},
    {.key = "vertex_rays",
     .flag = "--vertex-rays",
     .type = SettingType::Integer,
     .min = solver_limits::kMinVertexRays,
     .max = solver_limits::kMaxVertexRays,
     .help = "Rays per gathered point of the display pass (half towards the lights, half one bounce off the\n"
             "solved leaves): mesh vertices (with --vertex-bounce-factor x the bounce rays), display test\n"
             "points and fit points. The shadow rays only measure how much of the lights a point sees (their\n"
             "unoccluded light is exact), so a point whose first 32 all arrive or all are blocked stops there.\n"
             "0: no gather, vertices average the leaves around them",
     .get = [](const RefineJob& j) { return json(j.vertexRays); },
     .set = [](RefineJob& j, const json& v) { j.vertexRays = v.get<int>(); }},
    {.key = "vertex_error",
     .flag = "--vertex-error",
     .type = SettingType::Real,
     .min = 0,
     .max = 1,
     .help = "A stopping rule for every gathered point: a 32-ray pilot measures its noise, then it is gathered\n"
             "afresh with just the rays (at most its full count) whose standard error is this x its luminance.\n"
             "0: off, every point gets its full count (on the Cornell box the rule saved no rays at equal error)",
     .get = [](const RefineJob& j) { return json(j.vertexError); },
     .set = [](RefineJob& j, const json& v) { j.vertexError = v.get<double>(); }},
    {.key = "fit_rays",
     .flag = "--fit-rays",
     .type = SettingType::Integer,
     .min = 0,
     .max = solver_limits::kMaxVertexRays,
     .help = "Rays per fit point at most (--vertex-fit); fewer than a vertex's, as the fit averages them.\n"
             "0: --vertex-rays",
     .get = [](const RefineJob& j) { return json(j.fitRays); },
     .set = [](RefineJob& j, const json& v) { j.fitRays = v.get<int>(); }},
    {.key = "vertex_bounce_factor",
     .flag = "--vertex-bounce-factor",
     .type = SettingType::Integer,
     .min = 1,
     .max = 64,
     .help = "Mesh vertices trace this x the bounce rays of other gathered points: every face around a\n"
             "vertex shows its value, and the fit's near hits read it",
     .get = [](const RefineJob& j) { return json(j.vertexBounceFactor); },
     .set = [](RefineJob& j, const json& v) { j.vertexBounceFactor = v.get<int>(); }},
    {.key = "indirect_reuse",
     .flag = "--indirect-reuse",
     .type = SettingType::Real,
     .min = 0,
     .max = 1,
     .help = "Irradiance caching: on a face no wider than this x the harmonic mean distance of its corners'\n"
             "bounce hits (the scale the indirect light changes on), the fit's points trace half their shadow\n"
             "rays and no bounce rays, and take the indirect light interpolated from the corners; within 0.4 x\n"
             "this, so do the display refinement's test points, and a vertex beside two or more fully\n"
             "gathered ones takes theirs. Faces and vertices beside edges and contacts gather in full. 0: off",
     .get = [](const RefineJob& j) { return json(j.indirectReuse); },
     .set = [](RefineJob& j, const json& v) { j.indirectReuse = v.get<double>(); }},
    {.key = "near_hit_radius",
     .flag = "--near-hit-radius",
     .type = SettingType::Real,
     .min = 0,
     .max = 16,
     .help = "Bounce rays of the vertex gather that land closer than this x sqrt(area of the face hit)\n"
             "gather again where they land (4 shadow + 4 bounce rays) instead of reading that face's solved\n"
             "value: right next to contacts and concave edges (1.3x the rays of 0 on the Cornell box). 0: off",
     .get = [](const RefineJob& j) { return json(j.nearHitRadius); },
     .set = [](RefineJob& j, const json& v) { j.nearHitRadius = v.get<double>(); }},
    {.key = "vertex_precision",
     .flag = "--vertex-precision",
     .type = SettingType::Real,
     .min = 0,
     .max = 1,
     .help = "Relative standard error asked of each gathered point (vertex, fit point, display test point):\n"
             "noisier ones, on small dark faces say, are gathered again afresh with up to 16x the rays, the\n"
             "noisiest first, within as many rays again as the first estimates took. 0: one estimate each",
     .get = [](const RefineJob& j) { return json(j.vertexPrecision); },
     .set = [](RefineJob& j, const json& v) { j.vertexPrecision = v.get<double>(); }},
    {.key = "vertex_fit",
     .flag = "--vertex-fit",
     .type = SettingType::Integer,
     .min = 0,
     .max = 64,
     .help = "Points per face where the radiosity is also gathered, so each vertex value is the least-squares\n"
             "fit of the light over its faces (not the light at the vertex alone: right beside contacts and\n"
             "shadow edges a face shows its own mean); 0: the value at the vertex. Needs --vertex-rays > 0",
     .get = [](const RefineJob& j) { return json(j.vertexFit); },
     .set = [](RefineJob& j, const json& v) { j.vertexFit = v.get<int>(); }},
    {.key = "display_share",
     .flag = "--display-share",
     .type = SettingType::Real,
     .min = 0,
     .max = 0.95,
     .help = "Share of the faces added after the solve where the displayed (Gouraud) radiosity is\n"
             "furthest from the radiosity gathered inside the face (needs --vertex-rays > 0). With\n"
             "--max-faces the solver gets the rest of the budget; without, up to share/(1-share) x the\n"
             "solved leaves are added (0.5: as many again), fewer where no face's error is above its noise.\n"
             "0: none",
     .get = [](const RefineJob& j) { return json(j.displayShare); },
     .set = [](RefineJob& j, const json& v) { j.displayShare = v.get<double>(); }},
    {.key = "exposure",
     .flag = "--exposure",
     .type = SettingType::Real,
     .min = 0,
     .max = kUnbounded,
     .help = "Display exposure for 8-bit colours (0: automatic, 95th percentile -> white)",
     .get = [](const RefineJob& j) { return json(j.exposure); },
     .set = [](RefineJob& j, const json& v) { j.exposure = v.get<double>(); }},
    {.key = "tonemap",
     .flag = "--tonemap",
     .type = SettingType::Choice,
     .help = "Display values above the exposure's white: shoulder (a smooth curve on luminance, then\n"
             "desaturation toward it; hue kept, no channel clipped) or clip (each channel cut at 1)",
     .choices = toneCurveChoices,
     .get = [](const RefineJob& j) { return json(std::string(toneCurveName(j.tonemap))); },
     .set = [](RefineJob& j, const json& v) { j.tonemap = *toneCurveFromName(v.get<std::string>()); }},
    {.key = "triangulate",
     .flag = "--triangulate",
     .type = SettingType::Flag,
     .help = "Write triangles only, keeping T-vertices (crack-free on a GPU)",
     .get = [](const RefineJob& j) { return json(j.triangulate); },
     .set = [](RefineJob& j, const json& v) { j.triangulate = v.get<bool>(); }},
    {.key = "contact_cuts",
     .flag = "--contact-cuts",
     .type = SettingType::Flag,
     .help = "Cut patches along the surfaces standing on them (a block on a floor) and drop the pieces\n"
             "hidden inside solids, so no element straddles a contact line (--no-contact-cuts: as read)",
     .get = [](const RefineJob& j) { return json(j.contactCuts); },
     .set = [](RefineJob& j, const json& v) { j.contactCuts = v.get<bool>(); }},
    {.key = "simplify",
     .flag = "--simplify",
     .type = SettingType::Real,
     .min = 0,
     .max = 255,
     .unit = "display levels: 1/255 of white, linear",
     .help = "Simplify the display mesh (edge collapses, OpenMesh Decimater) while the shown colour moves by at\n"
             "most this at every removed vertex (interpolated on the result; any channel of the linear display\n"
             "value after exposure and tone curve, glTF's COLOR_0). Surface boundaries, creases and material\n"
             "edges are kept, so no crack opens. Every output (PLY, OBJ, glb) then gets the same triangles;\n"
             "not with --lightmap. 0: off",
     .get = [](const RefineJob& j) { return json(j.simplify); },
     .set = [](RefineJob& j, const json& v) { j.simplify = v.get<double>(); }},
    {.key = "scene_units",
     .flag = "--scene-units",
     .type = SettingType::Choice,
     .help = "Length unit of the scene's positions (auto: what the scene file says (an OBJ's '# radmesh units' line; glTF and "
             "COLLADA are metres, FBX its UnitScaleFactor), else metres)",
     .choices = sceneUnitChoices,
     .get = [](const RefineJob& j) { return json(j.sceneUnit ? std::string(j.sceneUnit->name) : std::string("auto")); },
     // The value is checked (one of the choices) before set() is called.
     .set = [](RefineJob& j, const json& v) { j.sceneUnit = lengthUnitFromName(v.get<std::string>()); }},
    {.key = "units",
     .flag = "--units",
     .type = SettingType::Choice,
     .help = "Length unit of the written positions: auto (.glb in metres, glTF's unit; PLY and OBJ in the\n"
             "scene's), scene (every file in the scene's) or a unit for every file",
     .choices = outputUnitChoices,
     .get =
         [](const RefineJob& j) {
           if (j.outputInSceneUnit) return json("scene");
           return json(j.outputUnit ? std::string(j.outputUnit->name) : std::string("auto"));
         },
     .set =
         [](RefineJob& j, const json& v) {
           const std::string name = v.get<std::string>();
           j.outputInSceneUnit = name == "scene";
           j.outputUnit = lengthUnitFromName(name);
         }},
    {.key = "max_faces",
     .flag = "--max-faces",
     .type = SettingType::Count,
     .min = 1,
     .max = kUnbounded,
     .nullable = true,
     .nullMeaning = [] { return std::string("none"); },
     .help = "Search eps (from --eps or the oracle's default, up to 12 solves) for at most N faces (leaves),\n"
             "as close to N as it gets; the report's face_budget lists the trials",
     .get = [](const RefineJob& j) { return optionalJson(j.maxFaces); },
     .set = [](RefineJob& j, const json& v) { j.maxFaces = v.is_null() ? std::nullopt : std::optional(v.get<std::size_t>()); }},
    {.key = "emission",
     .flag = "--emission",
     .type = SettingType::NamedColours,
     .min = 0,
     .max = kMaxLightValue,
     .help = "Make material NAME an emitter of radiance R,G,B, as if its MTL said 'Ke R G B' (emitted\n"
             "radiosity pi x R,G,B); repeat for several materials. Manifest: {\"NAME\": [R, G, B], ...}",
     .get = emissionJson,
     .set = setEmission},
    {.key = "sky",
     .flag = "--sky",
     .type = SettingType::Colour,
     .min = 0,
     .max = kMaxLightValue,
     .help = "Uniform sky around an open scene, as the radiosity B_sky it is equivalent to: a ray that\n"
             "escapes sees radiance B_sky/pi, so an unoccluded surface receives irradiance H = B_sky\n"
             "(B = rho x B_sky). A closed scene is unaffected; 0,0,0: no sky",
     .get = [](const RefineJob& j) { return colourJson(j.lighting.sky); },
     .set = [](RefineJob& j, const json& v) { j.lighting.sky = colourOf(v); }},
    {.key = "sky_rays",
     .flag = "--sky-rays",
     .type = SettingType::Count,
     .min = solver_limits::kMinSkyRays,
     .max = solver_limits::kMaxSkyRays,
     .help = "With --sky: rays per element that estimate how much of the sky it sees (standard error\n"
             "at most 0.5/sqrt(N) of B_sky per element)",
     .get = [](const RefineJob& j) { return json(j.solver.skyRays); },
     .set = [](RefineJob& j, const json& v) { j.solver.skyRays = v.get<int>(); }},
    {.key = "outputs",
     .flag = "--outputs",
     .type = SettingType::Formats,
     .help = "Output formats, e.g. [\"ply\", \"obj\"] (batch: one file per format)",
     .choices = formatChoices},
    {.key = "lightmap",
     .flag = "--lightmap",
     .type = SettingType::Flag,
     .help = "Batch: also bake a lightmap atlas, DIR/<name>/<name>.exr (refine names the file: --lightmap FILE.exr)",
     // Not a job field of its own: a job holds the atlas's path, which only the batch can make up
     // (from DIR and the scene's name), so batch reads this key itself.
     .get = [](const RefineJob& j) { return json(!j.lightmap.empty()); }},
    {.key = "texel_size",
     .flag = "--texel-size",
     .type = SettingType::Real,
     .min = 0,
     .max = kUnbounded,
     .unit = "world units",
     .help = "Lightmap texel size (0: automatic, the atlas's longer side ~1024 texels)",
     .get = [](const RefineJob& j) { return json(j.texelSize); },
     .set = [](RefineJob& j, const json& v) { j.texelSize = v.get<double>(); }},
    {.key = "lightmap_float",
     .flag = "--lightmap-float",
     .type = SettingType::Integer,
     .min = 16,
     .max = 32,
     .help = "Bits per EXR lightmap channel (needs --lightmap): 16 (half float, largest value 65504; a larger radiosity is\n"
             "clamped to it, with a warning) or 32 (float)",
     .values =
         [] {
           return std::vector<long long>{16, 32};
         },
     .get = [](const RefineJob& j) { return json(j.lightmapFloatBits); },
     .set = [](RefineJob& j, const json& v) { j.lightmapFloatBits = v.get<int>(); }},
    {.key = "reference_probes",
     .flag = "--reference-probes",
     .type = SettingType::Count,
     .min = 1,
     .max = 1e7,
     .help = "Reference probe points in the scene",
     .get = [](const RefineJob& j) { return json(j.reference.probes); },
     .set = [](RefineJob& j, const json& v) { j.reference.probes = v.get<int>(); }},
    {.key = "reference_paths",
     .flag = "--reference-paths",
     .type = SettingType::Count,
     .min = 0,
     .max = 1e6,
     .help = "Reference random walks per probe; 0: automatic, 2000 x 65536 paths shared over the probes (512 to 65536 each),\n"
             "so the Cornell box's reference noise is about 0.003",
     .get = [](const RefineJob& j) { return json(j.reference.pathsPerProbe); },
     .set = [](RefineJob& j, const json& v) { j.reference.pathsPerProbe = v.get<int>(); }},
    {.key = "discretisation_lines",
     .flag = "--discretisation-lines",
     .type = SettingType::Integer,
     .min = -1,
     .max = 1e10,
     .help = "With --reference: global lines for the discretisation error delta = (Ic - Id)/Ic; 0: skip,\n"
             "-1: automatic (8000 x leaves, 1e6 to 1.6e7). The report flags delta unreliable when the leaf\n"
             "pairs are undersampled",
     .get = [](const RefineJob& j) { return json(j.discretisationLines); },
     .set = [](RefineJob& j, const json& v) { j.discretisationLines = v.get<std::int64_t>(); }},
};

constexpr std::string_view kManifestKeys[] = {
    "oracle",   "solver",      "eps",           "samples",  "rays",        "iterations", "average",        "rays_per_leaf",
    "min_area", "max_depth",   "seed",          "threads",  "exposure",    "tonemap",    "triangulate",    "max_faces",
    "emission", "sky",         "sky_rays",      "outputs",  "lightmap",    "texel_size", "lightmap_float", "scene_units",
    "units",    "vertex_rays", "display_share", "simplify", "contact_cuts", "near_hit_radius",
    "vertex_fit", "vertex_precision", "vertex_error", "fit_rays", "vertex_bounce_factor", "indirect_reuse"};

bool isColourType(SettingType t) { return t == SettingType::Colour || t == SettingType::NamedColours; }

std::string rangeText(const Setting& s) {
  if (isColourType(s.type)) return "each channel between " + shortNumber(s.min) + " and " + shortNumber(s.max);
  if (s.values) {
    const std::vector<long long> values = s.values();
    std::string text;
    for (std::size_t i = 0; i < values.size(); ++i)
      text += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + std::to_string(values[i]);
    return text;
  }
  if (s.max == kUnbounded) return std::string(s.minExclusive ? "> " : ">= ") + shortNumber(s.min);
  return "between " + shortNumber(s.min) + " and " + shortNumber(s.max);
}

bool isWholeNumberType(SettingType t) { return t == SettingType::Count || t == SettingType::Integer; }

/// "R,G,B" (or "V") as the JSON the Colour check takes; nullopt when it is not 1 or 3 numbers.
std::optional<json> colourFromText(const std::string& text) {
  json channels = json::array();
  for (const std::string& item : commaItems(text)) {
    double value = 0;
    const char* end = item.data() + item.size();
    const auto [stop, error] = std::from_chars(item.data(), end, value);
    if (item.empty() || error != std::errc() || stop != end) return std::nullopt;
    channels.push_back(value);
  }
  if (channels.size() == 1) return channels[0];  // grey, as JSON writes it
  if (channels.size() != 3) return std::nullopt;
  return channels;
}

/// Colour: a grey number becomes three; the channels are checked by colourProblem.
json normalisedColour(const json& v) { return v.is_number() ? json::array({v, v, v}) : v; }

std::string colourProblem(const Setting& s, const json& v) {
  const std::string got = " (got " + v.dump() + ")";
  const json c = normalisedColour(v);
  if (!c.is_array() || c.size() != 3) return "must be a colour [r, g, b] (or one number for grey)" + got;
  for (const json& channel : c) {
    if (!channel.is_number() || !std::isfinite(channel.get<double>())) return "must have three finite numbers" + got;
    const double x = channel.get<double>();
    if (x < s.min || x > s.max) return "must have " + rangeText(s) + got;
  }
  return {};
}

}  // namespace

std::span<const Setting> allSettings() { return kSettings; }

const Setting* findSetting(std::string_view key) {
  for (const auto& s : kSettings)
    if (s.key == key) return &s;
  return nullptr;
}

const Setting& setting(std::string_view key) {
  if (const Setting* s = findSetting(key)) return *s;
  throw std::logic_error("settings schema: no setting '" + std::string(key) + "'");
}

std::span<const std::string_view> manifestKeys() { return kManifestKeys; }

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

std::string valueProblem(const Setting& s, const json& v) {
  if (v.is_null()) return s.nullable ? "" : "must not be null";
  const std::string got = " (got " + v.dump() + ")";
  switch (s.type) {
    case SettingType::Choice: {
      const auto names = s.choices();
      if (v.is_string())
        for (const auto& n : names)
          if (v.get<std::string>() == n) return {};
      return "must be one of " + joinNames(names) + got;
    }
    case SettingType::Flag:
      return v.is_boolean() ? "" : "must be true or false" + got;
    case SettingType::Formats: {
      const auto names = s.choices();
      if (!v.is_array() || v.empty()) return "must be a non-empty list of formats (" + joinNames(names) + ")" + got;
      for (const auto& f : v) {
        bool known = false;
        for (const auto& n : names) known = known || (f.is_string() && f.get<std::string>() == n);
        if (!known) return "has " + f.dump() + ", not a format (allowed: " + joinNames(names) + ")";
      }
      return {};
    }
    case SettingType::Colour:
      return colourProblem(s, v);
    case SettingType::NamedColours: {
      if (!v.is_object()) return "must be an object of named colours {\"NAME\": [r, g, b], ...}" + got;
      for (const auto& [name, colour] : v.items())
        if (std::string problem = colourProblem(s, colour); !problem.empty()) return "for '" + name + "' " + problem;
      return {};
    }
    case SettingType::Count:
      if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) return "must be an integer >= 0" + got;
      break;
    case SettingType::Integer:
      if (!v.is_number_integer()) return "must be an integer" + got;
      break;
    case SettingType::Real:
      if (!v.is_number() || !std::isfinite(v.get<double>())) return "must be a finite number" + got;
      break;
  }
  const double x = v.get<double>();
  const bool low = s.minExclusive ? !(x > s.min) : !(x >= s.min);
  if (low || x > s.max) return "must be " + rangeText(s) + got;
  if (s.values) {
    const std::vector<long long> values = s.values();
    if (std::find(values.begin(), values.end(), v.get<long long>()) == values.end()) return "must be " + rangeText(s) + got;
  }
  return {};
}

json checkedValue(const Setting& s, const json& value) {
  json v = value;
  // JSON writes 2e6 as a float; for a whole-number setting a float that is an exact whole
  // number is that integer, as the command line's exponent notation is (count_notation.h).
  if (isWholeNumberType(s.type) && v.is_number_float() && isExactWholeNumber(v.get<double>())) {
    const double x = v.get<double>();
    v = x >= 0 ? json(static_cast<std::uint64_t>(x)) : json(static_cast<std::int64_t>(x));
  }
  if (std::string problem = valueProblem(s, v); !problem.empty()) throw SettingError(std::string(s.key), problem);
  // One form per value, whatever was written: a grey number is its three channels.
  if (s.type == SettingType::Colour) v = normalisedColour(v);
  if (s.type == SettingType::NamedColours)
    for (auto& [name, colour] : v.items()) colour = normalisedColour(colour);
  return v;
}

json valueFromText(const Setting& s, const std::string& text) {
  const std::string quoted = " (got '" + text + "')";
  switch (s.type) {
    case SettingType::Choice:
      return checkedValue(s, json(text));
    case SettingType::Flag:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      throw SettingError(std::string(s.key), "must be true or false" + quoted);
    case SettingType::Formats: {
      json list = json::array();
      for (const std::string& item : commaItems(text)) {
        if (item.empty()) throw SettingError(std::string(s.key), "has an empty item" + quoted);
        list.push_back(item);
      }
      return checkedValue(s, list);
    }
    case SettingType::Colour: {
      const std::optional<json> colour = colourFromText(text);
      if (!colour) throw SettingError(std::string(s.key), "must be R,G,B (three numbers, or one for grey)" + quoted);
      return checkedValue(s, *colour);
    }
    case SettingType::NamedColours: {
      // The last '=': a material name may hold '=', a colour never does.
      const std::size_t equals = text.rfind('=');
      const std::optional<json> colour = equals == std::string::npos ? std::nullopt : colourFromText(text.substr(equals + 1));
      if (!colour) throw SettingError(std::string(s.key), "must be NAME=R,G,B (three numbers, or one for grey)" + quoted);
      return checkedValue(s, json::object({{text.substr(0, equals), *colour}}));
    }
    case SettingType::Count:
    case SettingType::Integer: {
      const std::string digits = expandCountNotation(text);  // "2e6" is 2000000
      const char* end = digits.data() + digits.size();
      if (s.type == SettingType::Count && !digits.empty() && digits.front() != '-') {
        std::uint64_t value = 0;
        const auto [stop, error] = std::from_chars(digits.data(), end, value);
        if (error == std::errc() && stop == end) return checkedValue(s, json(value));
      } else {
        std::int64_t value = 0;
        const auto [stop, error] = std::from_chars(digits.data(), end, value);
        if (error == std::errc() && stop == end) return checkedValue(s, json(value));
      }
      throw SettingError(std::string(s.key),
                         std::string(s.type == SettingType::Count ? "must be a whole number >= 0" : "must be a whole number") +
                             ", " + rangeText(s) + quoted);
    }
    case SettingType::Real: {
      double value = 0;
      const char* end = text.data() + text.size();
      const auto [stop, error] = std::from_chars(text.data(), end, value);
      if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value))
        throw SettingError(std::string(s.key), "must be a finite number, " + rangeText(s) + quoted);
      return checkedValue(s, json(value));
    }
  }
  throw std::logic_error("settings schema: unknown type");
}

bool isRepeatable(const Setting& s) { return s.type == SettingType::NamedColours; }

json valueFromTexts(const Setting& s, std::span<const std::string> texts) {
  if (!isRepeatable(s)) throw std::logic_error("settings schema: '" + std::string(s.key) + "' is not repeatable");
  json all = json::object();
  for (const std::string& text : texts) {
    const json item = valueFromText(s, text);  // named: items() refers into it
    for (const auto& [name, colour] : item.items()) {
      if (all.contains(name)) throw SettingError(std::string(s.key), "names '" + name + "' twice (got '" + text + "')");
      all[name] = colour;
    }
  }
  return all;
}

void applySetting(RefineJob& job, const Setting& s, const json& value) {
  if (!s.set) throw std::logic_error("settings schema: '" + std::string(s.key) + "' is not a refine-job field");
  s.set(job, checkedValue(s, value));
}

json defaultValue(const Setting& s) {
  if (s.type == SettingType::Formats) return json::array({"ply"});
  return s.get(RefineJob{});
}

std::string helpText(const Setting& s) {
  std::string text(s.help);
  if (!s.unit.empty()) text += " (" + std::string(s.unit) + ")";
  std::string facts;
  if (s.type == SettingType::Real || isWholeNumberType(s.type)) facts = rangeText(s);
  if (s.type == SettingType::Choice) facts = "one of " + joinNames(s.choices());
  if (isColourType(s.type)) facts = rangeText(s);
  const json d = defaultValue(s);
  if (d.is_null() && s.nullMeaning)
    facts += "; default " + s.nullMeaning();
  else if (s.type == SettingType::Colour)
    facts += "; default " + shortNumber(d[0].get<double>()) + "," + shortNumber(d[1].get<double>()) + "," +
             shortNumber(d[2].get<double>());
  else if (s.type == SettingType::NamedColours)
    facts += d.empty() ? "; default none" : "";
  else if (!d.is_null() && s.type != SettingType::Flag)
    facts += "; default " + (d.is_string() ? d.get<std::string>() : d.is_number() ? shortNumber(d.get<double>()) : d.dump());
  if (facts.empty()) return text;
  // On the help's last line when it fits in a terminal's 100 columns (CLI11 indents by 30).
  const std::size_t lastLine = text.size() - (text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  return text + (lastLine + facts.size() + 3 <= 70 ? " [" : "\n[") + facts + "]";
}

json settingsJson(const RefineJob& job, std::span<const std::string_view> keys) {
  json out = json::object();
  for (auto key : keys) {
    const Setting& s = setting(key);
    if (s.get) out[std::string(key)] = s.get(job);
  }
  return out;
}

}  // namespace radmesh::app
