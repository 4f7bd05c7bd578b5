// The JSON report of a refine run: a serialisation of RefineResult, nothing read back from it.
#pragma once

#include <nlohmann/json.hpp>

#include "app/pipeline.h"

namespace radmesh::app {

/// A measured relative L2 error with the reference's own noise taken out: the two add in
/// quadrature (independent errors), so sqrt(max(0, e² − noise²)) estimates the mesh's error.
double noiseCorrected(const ErrorMetrics& metrics, double referenceNoise);

/// Every ray and second a refine run spent, by stage, so that no stage's cost hides behind
/// another's: the summary's cost line, the report's "cost" and compare's CSV all read this.
/// The evaluation against the reference (its path tracing, Δ) is not the run's cost and is
/// left out; it is reported beside the error.
struct RunCost {
  std::uint64_t radiosityRays = 0;  ///< the kept solve's radiosity rays, sky rays included
  std::uint64_t skyRays = 0;        ///< of radiosityRays, the sky's
  std::uint64_t oracleRays = 0;     ///< the kept solve's oracle shadow rays
  std::uint64_t searchRays = 0;     ///< the face budget's other trial solves (radiosity + oracle)
  std::uint64_t vertexRays = 0;     ///< display pass: the mesh vertices' gathers (near hits included)
  std::uint64_t testPointRays = 0;  ///< display pass: the display refinement's test points
  std::uint64_t fitPointRays = 0;   ///< display pass: the vertex fit's points
  double readSeconds = 0, buildSeconds = 0;
  double solveSeconds = 0;    ///< the kept solve
  double searchSeconds = 0;   ///< the other trial solves
  double displaySeconds = 0;  ///< the display pass
  double outputSeconds = 0;   ///< the rest up to the last file written: export, simplify, lightmap, write (and what no stage timed)
  double totalSeconds = 0;    ///< start to the last file written (RunTimes::meshing)

  std::uint64_t gatherRays() const { return vertexRays + testPointRays + fitPointRays; }
  std::uint64_t totalRays() const { return radiosityRays + oracleRays + searchRays + gatherRays(); }
};

/// The cost of `result`, stage by stage. A pure function.
RunCost runCost(const RefineResult& result);

/// The report `refine --report` writes (and batch extends): scene, settings (the schema's
/// keys), counts, power, element budget, seconds, exposure, memory, outputs, and the face
/// budget, lightmap and error sections when the run had them.
nlohmann::json reportJson(const RefineResult& result);

}  // namespace radmesh::app
