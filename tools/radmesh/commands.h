// Subcommand registration for the radmesh command line (one file per subcommand).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace radmesh::cli {

/// A registered subcommand: run() returns the process exit code (0 ok, 1 input/runtime error).
using CommandRunner = std::function<int()>;

/// Adds `refine` to app; the returned runner executes it after parsing.
CommandRunner addRefineCommand(CLI::App& app);

/// Adds `batch` (many scenes from a manifest, through the refine pipeline) to app.
CommandRunner addBatchCommand(CLI::App& app);

/// Adds `reference` (path-traced reference radiosity at probes, cached) to app.
CommandRunner addReferenceCommand(CLI::App& app);

/// Adds `render` (a refined mesh or a scene ray cast to PNG: wireframe and Gouraud images) to app.
CommandRunner addRenderCommand(CLI::App& app);

/// Adds `compare` (the oracles at matched face counts against a reference: CSV, JSON, charts) to app.
CommandRunner addCompareCommand(CLI::App& app);

/// Adds `failures` (every oracle on the "where methods fail" scenes: yes/no per failure, CSV) to app.
CommandRunner addFailuresCommand(CLI::App& app);

}  // namespace radmesh::cli
