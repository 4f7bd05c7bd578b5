// Command-line options generated from the settings schema (app/settings.h): every subcommand
// binds the settings it takes here, so a setting has one flag, one help text, one check.
#pragma once

#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/refine_job.h"
#include "app/settings.h"

namespace radmesh::cli {

/// The schema settings one subcommand takes, bound to CLI11 options as text and parsed after
/// CLI11 is done, with the schema's check: a bad value is a UsageError naming the flag
/// ("--samples must be between 2 and 1024 (got 1)"), the same words a manifest gets.
class SettingOptions {
 public:
  /// Adds one option per key to cmd (help from the schema, with the default). A Flag setting
  /// becomes --name and --no-name. helpSuffix is appended to every help (e.g. "(overrides the
  /// manifest)"). May be called several times, to place options among others in --help.
  void add(CLI::App* cmd, std::span<const std::string_view> keys, std::string_view helpSuffix = {});
  void add(CLI::App* cmd, std::initializer_list<std::string_view> keys, std::string_view helpSuffix = {}) {
    add(cmd, std::span<const std::string_view>(keys.begin(), keys.size()), helpSuffix);
  }

  /// Adds one schema setting under another flag (`reference --probes` is reference_probes);
  /// the help is the schema's unless help is given.
  void addAlias(CLI::App* cmd, std::string_view key, const std::string& flag, const std::string& help = {});

  /// Adds an option whose value is a comma-separated list of the setting's values (compare's
  /// --samples 4,10), under its own flag (e.g. "--oracles"). Items are checked one by one;
  /// an empty item or a value given twice is refused.
  void addList(CLI::App* cmd, std::string_view key, const std::string& flag, const std::string& help);

  /// The settings given on the command line, parsed and checked, as key -> JSON value.
  /// Throws UsageError naming the flag.
  nlohmann::json given() const;
  /// A list option's values (empty when not given). Throws UsageError naming its flag.
  std::vector<nlohmann::json> list(std::string_view key) const;
  /// Stores the given settings in job (a schema setting that is a job field).
  void applyTo(app::RefineJob& job) const;
  /// The CLI11 option of a key (for "given?" tests and messages), or nullptr.
  CLI::Option* option(std::string_view key) const;
  /// The flags of the given settings, for "X applies only to …" messages.
  std::vector<std::string> givenFlags() const;

 private:
  struct Bound {
    const app::Setting* setting = nullptr;
    CLI::Option* option = nullptr;
    std::string flag;
    std::string text;
    std::vector<std::string> texts;  ///< a repeatable setting's occurrences
    bool flagValue = false;
    bool isList = false;
  };
  std::vector<std::unique_ptr<Bound>> bound_;  // stable addresses: CLI11 writes into them
};

}  // namespace radmesh::cli
