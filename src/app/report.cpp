// The JSON report of a refine run (see report.h).
#include "app/report.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "app/settings.h"

namespace radmesh::app {

using nlohmann::json;

namespace {

json metricsReport(const ErrorMetrics& m, double noise) {
  return {{"rel_l2_luminance", m.relativeL2Luminance},
          {"rel_l2_luminance_noise_corrected", noiseCorrected(m, noise)},
          {"rel_l2_rgb", {m.relativeL2[0], m.relativeL2[1], m.relativeL2[2]}},
          {"p95_luminance", m.percentile95}};
}

/// Per region: probe count, area, the reference noise over it and the flat/Gouraud metrics.
json regionsReport(const MeshError& e) {
  json out = json::object();
  for (const auto& [name, r] : e.regions)
    out[name] = {{"probes", r.probes},
                 {"area", r.area},
                 {"reference_noise", r.referenceNoise},
                 {"flat", metricsReport(r.flat, r.referenceNoise)},
                 {"gouraud", metricsReport(r.gouraud, r.referenceNoise)}};
  return out;
}

/// Per planar surface: mean B of the mesh (solution: the leaves; displayed: the Gouraud surface)
/// and of the reference (RGB and luminance), the reference's standard error, and their relative
/// differences in luminance.
json surfacesReport(const std::vector<SurfaceMean>& surfaces) {
  json out = json::array();
  auto rgb = [](const Rgb& c) { return json::array({c.r, c.g, c.b}); };
  for (const SurfaceMean& m : surfaces) {
    json surface = {{"name", m.name},
                    {"area", m.area},
                    {"probes", m.probes},
                    {"solution", rgb(m.solution)},
                    {"reference", rgb(m.reference)},
                    {"reference_standard_error", rgb(m.referenceStandardError)},
                    {"solution_luminance", m.solution.luminance()},
                    {"reference_luminance", m.reference.luminance()},
                    {"reference_luminance_standard_error", m.referenceLuminanceStandardError},
                    {"relative_difference", m.relativeDifference},
                    {"standard_errors", m.standardErrors},
                    {"emitter", m.emitter}};
    if (m.displayed) {
      surface["displayed"] = rgb(*m.displayed);
      surface["displayed_luminance"] = m.displayed->luminance();
      surface["displayed_relative_difference"] = m.displayedRelativeDifference;
    }
    out.push_back(std::move(surface));
  }
  return out;
}

json errorReport(const ErrorRecord& record) {
  const MeshError& e = record.error;
  json out = {{"flat", metricsReport(e.flat, e.referenceNoise)},
              {"gouraud", metricsReport(e.gouraud, e.referenceNoise)},
              {"reference_noise", e.referenceNoise},
              {"reference",
               {{"probes", record.reference.probes},
                {"paths_per_probe", record.reference.pathsPerProbe},
                {"rays", record.reference.rays},
                {"seconds", record.reference.seconds},
                {"cached", record.reference.cached}}},
              {"regions", regionsReport(e)},
              {"regions_settings", {{"edge_band", record.edgeBand}, {"emitter_samples", record.emitterSamples}}},
              {"surfaces", surfacesReport(record.surfaces)}};
  if (record.discretisation) {
    const DiscretisationEstimate& d = record.discretisation->estimate;
    out["discretisation"] = {{"delta", d.error},
                             {"reliable", record.discretisation->reliable},
                             {"bias_correction_bits", d.biasBits},
                             {"delta_uncorrected", d.errorUncorrected},
                             {"continuous_mi_bits", d.continuousMI},
                             {"discrete_mi_bits", d.discreteMICorrected},
                             {"discrete_mi_plugin_bits", d.discreteMI},
                             {"lines", d.lines},
                             {"segments", d.segments},
                             {"leaf_pairs", d.leafPairs},
                             {"seconds", record.discretisation->seconds}};
  }
  return out;
}

/// The settings every report lists; texel_size, lightmap_float, max_faces and sky_rays join
/// when the run used them.
constexpr std::string_view kReportSettings[] = {
    "solver",   "oracle",    "eps",  "samples",     "rays",          "iterations",  "average", "rays_per_leaf",
    "min_area", "max_depth", "seed", "threads",     "triangulate",   "exposure",    "tonemap", "scene_units",
    "units",    "emission",  "sky",  "vertex_rays", "display_share", "contact_cuts", "near_hit_radius", "vertex_fit",
    "vertex_precision", "vertex_error", "fit_rays", "vertex_bounce_factor", "indirect_reuse"};

}  // namespace

double noiseCorrected(const ErrorMetrics& m, double noise) {
  return std::sqrt(std::max(0.0, m.relativeL2Luminance * m.relativeL2Luminance - noise * noise));
}

RunCost runCost(const RefineResult& r) {
  RunCost c;
  const SolverStats& s = r.stats;
  c.radiosityRays = s.radiosityRays;
  c.skyRays = s.skyRays;
  c.oracleRays = s.oracleShadowRays;
  if (r.faceBudget) {
    c.searchRays = r.faceBudget->searchRays;
    c.searchSeconds = r.faceBudget->searchSeconds;
  }
  if (r.displayRefine) {
    c.vertexRays = r.displayRefine->vertexRays;
    c.testPointRays = r.displayRefine->testPointRays;
    c.fitPointRays = r.displayRefine->fitPointRays;
  } else if (r.vertexGather) {
    c.vertexRays = r.vertexGather->vertexRays;
    c.fitPointRays = r.vertexGather->fitPointRays;
  }
  c.readSeconds = r.seconds.read;
  c.buildSeconds = r.seconds.build;
  c.solveSeconds = s.secondsTotal;
  c.displaySeconds = r.seconds.display;
  c.totalSeconds = r.seconds.meshing;
  c.outputSeconds = std::max(0.0, c.totalSeconds - c.readSeconds - c.buildSeconds - c.solveSeconds - c.searchSeconds -
                                      c.displaySeconds);
  return c;
}

json reportJson(const RefineResult& r) {
  const SolverStats& s = r.stats;
  json settings = settingsJson(r.job, kReportSettings);
  if (r.lightmap) {
    settings["texel_size"] = r.job.texelSize;
    settings["lightmap_float"] = r.job.lightmapFloatBits;
  }
  if (r.faceBudget) settings["max_faces"] = *r.job.maxFaces;
  if (r.simplify) settings["simplify"] = r.job.simplify;
  const bool sky = r.job.lighting.sky.maxComponent() > 0;
  if (sky) settings["sky_rays"] = r.job.solver.skyRays;
  json report = {{"scene", r.scenePath.string()},
                 {"scene_name", r.sceneName},
                 {"settings", std::move(settings)},
                 {"counts",
                  {{"patches", r.patchesRead},
                   {"patches_meshed", r.patches},
                   {"contact_cut_patches", r.preparation.cutPatches},
                   {"contact_pieces", r.preparation.pieces},
                   {"hidden_pieces_removed", r.preparation.hiddenPieces},
                   {"radiosity_rays", s.radiosityRays},
                   {"oracle_evaluations", s.oracleEvaluations},
                   {"oracle_shadow_rays", s.oracleShadowRays},
                   {"splits", s.splits},
                   {"leaves", s.leaves},
                   {"iterations", s.iterations},
                   {"links", s.links},
                   {"links_accepted", s.linksAccepted},
                   {"links_spread_over_source_parts", s.linksSpreadOverSourceParts},
                   {"faces_written", r.facesWritten},
                   {"bytes_per_leaf", s.bytesPerLeaf}}},
                 {"power", {{"threshold", s.threshold}, {"emitted", s.emittedPower}, {"unshot_left", s.unshotPowerLeft}}},
                 {"element_budget", {{"max_elements", r.job.solver.maxElements}, {"reached", s.elementBudgetReached}}},
                 {"seconds",
                  {{"read", r.seconds.read},
                   {"build", r.seconds.build},
                   {"trace", s.secondsTrace},
                   {"oracle", s.secondsOracle},
                   {"refine", s.secondsRefine},
                   {"solve", s.secondsTotal},
                   {"write", r.seconds.write},
                   {"total", r.seconds.total}}},
                 {"exposure", r.exposure},
                 {"display",
                  {{"exposure", r.exposure},
                   {"tonemap", std::string(toneCurveName(r.job.tonemap))},
                   {"clipped_area_fraction", r.clippedAreaFraction}}},
                 {"mesh_quality",
                  {{"aspect_bound", r.aspect.bound},
                   {"faces_above_bound", r.aspect.elongatedFaces},
                   {"face_share_above_bound", r.aspect.faceShare()},
                   {"area_share_above_bound", r.aspect.areaShare()},
                   {"leaves_at_area_floor", r.leavesAtAreaFloor},
                   {"area_share_at_area_floor", r.areaShareAtFloor}}},
                 {"peak_rss_bytes", r.peakResidentBytes},
                 {"outputs", r.job.outputs}};
  if (r.vertexGather) report["vertex_gather"] = {{"rays", r.vertexGather->rays}, {"seconds", r.vertexGather->seconds}};
  if (r.displayRefine)
    report["display_refine"] = {{"splits", r.displayRefine->splits},
                                {"rounds", r.displayRefine->rounds},
                                {"rays", r.displayRefine->rays},
                                {"vertex_rays", r.displayRefine->vertexRays},
                                {"test_point_rays", r.displayRefine->testPointRays},
                                {"fit_point_rays", r.displayRefine->fitPointRays},
                                {"test_points", r.displayRefine->testPoints},
                                {"test_points_at_vertices", r.displayRefine->testPointsAtVertices},
                                {"test_points_shared", r.displayRefine->testPointsShared},
                                {"vertices", r.displayRefine->vertices},
                                {"vertices_interpolated", r.displayRefine->verticesInterpolated},
                                {"fit_faces", r.displayRefine->fitFaces},
                                {"fit_faces_reusing_corners", r.displayRefine->fitFacesReusing},
                                {"seconds", r.displayRefine->seconds},
                                {"stop", r.displayRefine->stop == DisplayRefineStop::Budget ? "budget" : "none_measurable"}};
  json outputUnits = json::array();
  for (const auto& o : r.units.outputs) outputUnits.push_back({{"file", o.file}, {"unit", o.unit}, {"scale", o.scale}});
  report["units"] = {{"scene", std::string(r.units.scene.name)},
                     {"scene_metres", r.units.scene.metres},
                     {"scene_source", r.units.source},
                     {"outputs", std::move(outputUnits)}};
  if (r.lightmap) {
    const LightmapRecord& l = *r.lightmap;
    report["lightmap"] = {{"file", l.file},
                          {"png", l.png},
                          {"width", l.width},
                          {"height", l.height},
                          {"texel_size", l.texelSize},
                          {"texel_size_automatic", l.texelSizeAutomatic},
                          {"padding", l.padding},
                          {"charts", l.charts},
                          {"chart_texels", l.chartTexels},
                          {"gutter_texels", l.gutterTexels},
                          {"float_bits", l.floatBits},
                          {"largest_radiosity", l.largestRadiosity},
                          {"clamped_texels", l.clampedTexels},
                          {"seconds", l.seconds}};
  }
  if (r.faceBudget) {
    json trials = json::array();
    for (const auto& t : r.faceBudget->trials)
      trials.push_back({{"eps", t.epsilon}, {"faces", t.faces}, {"rays", t.rays}, {"seconds", t.seconds}});
    report["face_budget"] = {
        {"target", r.faceBudget->target},  {"solver_target", r.faceBudget->solverTarget}, {"eps", r.faceBudget->epsilon},
        {"faces", r.faceBudget->faces},    {"solver_faces", r.faceBudget->solverFaces},   {"trials", std::move(trials)},
        {"seconds", r.faceBudget->seconds}};
  }
  if (r.simplify) {
    const SimplifyRecord& m = *r.simplify;
    report["simplify"] = {{"tolerance_display_levels", m.tolerance},
                          {"triangles_before", m.stats.trianglesBefore},
                          {"triangles_after", m.stats.trianglesAfter},
                          {"vertices_before", m.stats.verticesBefore},
                          {"vertices_after", m.stats.verticesAfter},
                          {"locked_boundary_vertices", m.stats.lockedVertices},
                          {"largest_colour_change_display_levels", m.stats.largestColourChange},
                          {"seconds", m.seconds}};
  }
  if (r.error) report["error"] = errorReport(*r.error);
  const RunCost c = runCost(r);
  report["cost"] = {{"rays",
                     {{"radiosity", c.radiosityRays},
                      {"sky", c.skyRays},
                      {"oracle", c.oracleRays},
                      {"face_budget_search", c.searchRays},
                      {"gather_vertices", c.vertexRays},
                      {"gather_test_points", c.testPointRays},
                      {"gather_fit_points", c.fitPointRays},
                      {"gather", c.gatherRays()},
                      {"total", c.totalRays()}}},
                    {"seconds",
                     {{"read", c.readSeconds},
                      {"build", c.buildSeconds},
                      {"solve", c.solveSeconds},
                      {"face_budget_search", c.searchSeconds},
                      {"display_pass", c.displaySeconds},
                      {"output", c.outputSeconds},
                      {"total", c.totalSeconds}}}};
  if (sky) {
    // The sky's rays are radiosity rays too (counts.radiosity_rays includes them).
    report["counts"]["sky_rays"] = s.skyRays;
    report["power"]["sky"] = s.skyPower;
  }
  return report;
}

}  // namespace radmesh::app
