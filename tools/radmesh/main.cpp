// radmesh: command-line entry point; the only place that turns errors into exit codes.
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>
#include <OpenMesh/Core/System/omstream.hh>

#include "app/settings.h"
#include "commands.h"
#include "core/cancel.h"
#include "core/error.h"

namespace {

/// Makes an error message safe for a terminal: valid UTF-8 is kept, control bytes and invalid
/// sequences (from binary junk quoted by a reader) become \xNN escapes.
std::string printable(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    std::size_t length = byte < 0x80 ? 1 : (byte >> 5) == 0x6 ? 2 : (byte >> 4) == 0xE ? 3 : (byte >> 3) == 0x1E ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (valid && (length > 1 || (byte >= 0x20 && byte != 0x7F) || byte == '\n')) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", byte);
      out += escaped;
      ++i;
    }
  }
  return out;
}

void printError(const char* message) { std::fprintf(stderr, "radmesh: error: %s\n", printable(message).c_str()); }

}  // namespace

int main(int argc, char** argv) {
  // OpenMesh reports a refused face ("PolyMeshT::add_face: complex edge") on its own global
  // error stream; RadiosityMesh handles that case itself, and our logs go through callbacks.
  // Muted once here, before any thread starts (toggling it per mesh raced in `batch -j`).
  ::omerr().disable();
  CLI::App app{
      "radmesh: meshes the surfaces of a diffuse scene for its lighting (hierarchical radiosity with\n"
      "pluggable refinement oracles) and writes the lit, refined mesh.\n\n"
      "Exit codes: 0 success, 1 input or runtime error, 2 usage error.",
      "radmesh"};
  app.set_version_flag("--version", std::string("radmesh ") + RADMESH_VERSION);
  app.require_subcommand(1);
  const radmesh::cli::CommandRunner refine = radmesh::cli::addRefineCommand(app);
  const radmesh::cli::CommandRunner batch = radmesh::cli::addBatchCommand(app);
  const radmesh::cli::CommandRunner reference = radmesh::cli::addReferenceCommand(app);
  const radmesh::cli::CommandRunner render = radmesh::cli::addRenderCommand(app);
  const radmesh::cli::CommandRunner compare = radmesh::cli::addCompareCommand(app);
  const radmesh::cli::CommandRunner failures = radmesh::cli::addFailuresCommand(app);

  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == argv[1];
    }
    if (!found) {
      std::fprintf(stderr, "radmesh: error: unknown subcommand '%s' (known: %s); see radmesh --help\n",
                   printable(argv[1]).c_str(), known.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; genuine usage errors exit with 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("refine")) return refine();
    if (app.got_subcommand("batch")) return batch();
    if (app.got_subcommand("reference")) return reference();
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("compare")) return compare();
    if (app.got_subcommand("failures")) return failures();
  } catch (const radmesh::InputError& e) {
    printError(e.what());
    return 1;
  } catch (const radmesh::SettingError& e) {
    // From the library, which names the setting's key: name it as the user typed it.
    const radmesh::app::Setting* s = radmesh::app::findSetting(e.key());
    printError(((s ? std::string(s->flag) : e.key()) + " " + e.problem()).c_str());
    return 2;
  } catch (const radmesh::UsageError& e) {
    printError(e.what());
    return 2;
  } catch (const radmesh::Cancelled&) {
    printError("interrupted");
    return 130;
  } catch (const std::exception& e) {
    printError(e.what());
    return 1;
  }
  return 2;
}
