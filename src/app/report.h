// The JSON report of a refine run: a serialisation of RefineResult, nothing read back from it.
#pragma once

#include <nlohmann/json.hpp>

#include "app/pipeline.h"

namespace radmesh::app {

/// A measured relative L2 error with the reference's own noise taken out: the two add in
/// quadrature (independent errors), so sqrt(max(0, e² − noise²)) estimates the mesh's error.
double noiseCorrected(const ErrorMetrics& metrics, double referenceNoise);

/// The report `refine --report` writes (and batch extends): scene, settings (the schema's
/// keys), counts, power, element budget, seconds, exposure, memory, outputs, and the face
/// budget, lightmap and error sections when the run had them.
nlohmann::json reportJson(const RefineResult& result);

}  // namespace radmesh::app
