// radmesh: command-line entry point; the only place that turns errors into exit codes.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"radmesh: meshes the surfaces of a diffuse scene for its lighting (hierarchical radiosity with\n"
               "pluggable refinement oracles) and writes the lit, refined mesh.\n\n"
               "Exit codes: 0 success, 1 input or runtime error, 2 usage error.",
               "radmesh"};
  app.set_version_flag("--version", std::string("radmesh ") + RADMESH_VERSION);
  app.require_subcommand(1);
  const radmesh::cli::CommandRunner refine = radmesh::cli::addRefineCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; genuine usage errors exit with 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("refine")) return refine();
  } catch (const radmesh::InputError& e) {
    std::fprintf(stderr, "radmesh: error: %s\n", e.what());
    return 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "radmesh: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radmesh: error: %s\n", e.what());
    return 1;
  }
  return 2;
}
