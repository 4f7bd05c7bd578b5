// Console output of a single interactive run: log lines and the solver's progress on stderr.
#pragma once

#include "app/pipeline.h"
#include "terminal.h"

namespace radmesh::cli {

/// The callbacks of a single interactive job (refine, render): log lines on stderr and the
/// solver's iterations as a progress line, which a log line first ends.
app::JobCallbacks consoleCallbacks(ProgressLine& progressLine);

}  // namespace radmesh::cli
