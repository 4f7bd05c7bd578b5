// The settings schema: every refine setting once — key, flag, type, range, default, unit, help —
// from which the command-line options, the manifest and config checks, --print-config and the
// report's settings are all generated, so a setting is added in one place and refused the same
// way everywhere.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/refine_job.h"

namespace radmesh::app {

/// The JSON type (and text syntax) of a setting's value.
enum class SettingType {
  Choice,   ///< one of choices() (a string)
  Real,     ///< a finite number
  Count,    ///< a whole number >= 0; exponent notation naming a whole number is accepted (2e6)
  Integer,  ///< a whole number, possibly negative
  Flag,     ///< true or false
  Formats,  ///< a non-empty list of output format names (batch: one file per format)
  /// An RGB triple [r, g, b] (text "R,G,B"), each channel in [min, max]; one number v (text
  /// "V") is the grey [v, v, v].
  Colour,
  /// Named colours {"name": [r, g, b], ...}: repeatable on the command line, one "NAME=R,G,B"
  /// per occurrence (split at the last '=', so a name may hold '='); each colour as Colour.
  NamedColours,
};

/// One refine setting. Values are JSON (the manifest's form); a command-line text becomes one
/// through valueFromText(). The default is the value in a default-constructed RefineJob.
struct Setting {
  std::string_view key;   ///< manifest / config / report key, e.g. "min_area"
  std::string_view flag;  ///< command-line flag, e.g. "--min-area"
  SettingType type;
  /// Inclusive range of a number (Real, Count, Integer) or of each channel (Colour,
  /// NamedColours); minExclusive makes min exclusive.
  double min = 0;
  double max = 0;
  bool minExclusive = false;
  /// null is allowed and means what nullMeaning() says (e.g. eps: the oracle's default); --help
  /// shows it as the default when the default is null.
  bool nullable = false;
  std::string (*nullMeaning)() = nullptr;
  // `= {}`: without it GCC 12 warns (-Wmissing-field-initializers) once the table grows.
  std::string_view unit = {};  ///< "" when dimensionless
  std::string_view help;  ///< one or more lines, without the default (helpText() adds it)
  /// Choice and Formats: the allowed names.
  std::vector<std::string> (*choices)() = nullptr;
  /// Integer: when set, the only values allowed within the range (e.g. 16 or 32 bits).
  std::vector<long long> (*values)() = nullptr;
  /// The setting's value in a job (null for an unset optional). nullptr: not a job field (outputs).
  nlohmann::json (*get)(const RefineJob&) = nullptr;
  /// Stores a checked value (checkedValue()) in a job.
  void (*set)(RefineJob&, const nlohmann::json&) = nullptr;
};

/// Every setting, in the order --print-config and help list them.
std::span<const Setting> allSettings();
/// The setting with this key, or nullptr.
const Setting* findSetting(std::string_view key);
/// The setting with this key; throws std::logic_error for an unknown key (a programming error).
const Setting& setting(std::string_view key);
/// The keys of the settings a manifest or config file may give (the batch settings).
std::span<const std::string_view> manifestKeys();

/// What is wrong with a JSON value for s, empty when it is fine. Says what is allowed and what
/// was given: "must be between 2 and 1024 (got 1)". Does not name the setting (the caller
/// does, as the user wrote it: "--samples" or "'samples'").
std::string valueProblem(const Setting& s, const nlohmann::json& value);
/// The value normalised (a float that is a whole number becomes that integer for Count and
/// Integer, as JSON writes 2e6 as a float) and checked. Throws SettingError(key, problem).
nlohmann::json checkedValue(const Setting& s, const nlohmann::json& value);
/// A command-line text as the setting's checked JSON value: numbers in C syntax, counts also
/// in exponent notation, choices by name, Formats comma-separated, Flag "true"/"false".
/// Throws SettingError(key, problem). NamedColours: one "NAME=R,G,B" item.
nlohmann::json valueFromText(const Setting& s, const std::string& text);
/// The items of a comma-separated text ("a,,b" gives "a", "", "b"; "" gives one empty item):
/// the one splitter of colours, format lists and compare's option lists, whose callers name an
/// empty item in their own words.
std::vector<std::string> commaItems(std::string_view text);
/// Whether the setting may be given several times on the command line (NamedColours).
bool isRepeatable(const Setting& s);
/// All occurrences of a repeatable setting as one checked value (NamedColours: one object; a
/// name given twice is refused). Throws SettingError(key, problem); std::logic_error for a
/// setting that is not repeatable.
nlohmann::json valueFromTexts(const Setting& s, std::span<const std::string> texts);
/// Stores a value in job after checkedValue(). Throws SettingError; std::logic_error for a
/// setting that is not a job field (outputs).
void applySetting(RefineJob& job, const Setting& s, const nlohmann::json& value);

/// The default value (that of RefineJob{}; outputs: ["ply"]).
nlohmann::json defaultValue(const Setting& s);
/// Help for a command-line option: the help, the unit, the range and the default.
std::string helpText(const Setting& s);
/// The values of the given settings in job, as a JSON object key -> value.
nlohmann::json settingsJson(const RefineJob& job, std::span<const std::string_view> keys);

/// "a, b, c": the allowed names, for messages.
std::string joinNames(const std::vector<std::string>& names);

}  // namespace radmesh::app
