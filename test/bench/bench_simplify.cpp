// Benchmark of the display-mesh simplification (mesh/simplify.h) on the Cornell box's default
// mesh (default refine settings, solved once outside the timed loop), at three tolerances.
#include <benchmark/benchmark.h>

#include <string>

#include "app/pipeline.h"
#include "mesh/simplify.h"
#include "surface/triangulate.h"

namespace radmesh {
namespace {

/// The triangles `radmesh refine cornell-box --triangulate` writes, and their display mapping.
struct CornellDisplayMesh {
  ExportMesh triangles;
  DisplayMapping display;
  CornellDisplayMesh() {
    app::RefineJob job;
    job.scene = std::string(RADMESH_DATA_DIR) + "/scenes/cornell_box.obj";
    app::RefineResult result = app::runJob(job, {}, {.keepPolygons = true});
    triangles = triangulated(*result.polygons);
    display = DisplayMapping{result.exposure, job.tonemap};
  }
};

const CornellDisplayMesh& cornell() {
  static const CornellDisplayMesh mesh;  // solved once per benchmark process
  return mesh;
}

/// simplified() alone (the triangulation is not timed); range(0): tolerance in display levels.
void BM_SimplifyCornellDefault(benchmark::State& state) {
  const CornellDisplayMesh& mesh = cornell();
  SimplifyOptions options;
  options.tolerance = static_cast<double>(state.range(0));
  options.display = mesh.display;
  SimplifyStats stats;
  for (auto _ : state) {
    SimplifiedMesh s = simplified(mesh.triangles, options, &stats);
    benchmark::DoNotOptimize(s.mesh.faceCount());
  }
  state.counters["triangles_before"] = static_cast<double>(stats.trianglesBefore);
  state.counters["triangles_after"] = static_cast<double>(stats.trianglesAfter);
  state.counters["triangles_in_per_s"] =
      benchmark::Counter(static_cast<double>(stats.trianglesBefore), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimplifyCornellDefault)->Arg(1)->Arg(2)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace radmesh
