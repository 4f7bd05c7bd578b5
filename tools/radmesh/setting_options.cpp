// Command-line options from the settings schema (see setting_options.h).
#include "setting_options.h"

#include "core/error.h"

namespace radmesh::cli {

using nlohmann::json;

namespace {

/// The value's kind in --help.
std::string typeName(const app::Setting& s) {
  switch (s.type) {
    case app::SettingType::Choice:
      return "NAME";
    case app::SettingType::Formats:
      return "LIST";
    case app::SettingType::Real:
      return "NUMBER";
    case app::SettingType::Colour:
      return "R,G,B";
    case app::SettingType::NamedColours:
      return "NAME=R,G,B";
    default:
      return "INT";
  }
}

}  // namespace

void SettingOptions::add(CLI::App* cmd, std::span<const std::string_view> keys, std::string_view helpSuffix) {
  for (auto key : keys) {
    auto bound = std::make_unique<Bound>();
    bound->setting = &app::setting(key);
    bound->flag = std::string(bound->setting->flag);
    std::string help = app::helpText(*bound->setting);
    if (!helpSuffix.empty()) help += " " + std::string(helpSuffix);
    if (bound->setting->type == app::SettingType::Flag) {
      bound->option = cmd->add_flag(bound->flag + ",!--no-" + bound->flag.substr(2), bound->flagValue, help);
    } else if (app::isRepeatable(*bound->setting)) {
      // One item per occurrence (--emission a=1,1,1 --emission b=2,2,2): a following SCENE
      // argument is never taken for a second item.
      bound->option =
          cmd->add_option(bound->flag, bound->texts, help)->allow_extra_args(false)->type_name(typeName(*bound->setting));
    } else {
      bound->option = cmd->add_option(bound->flag, bound->text, help)->type_name(typeName(*bound->setting));
    }
    bound_.push_back(std::move(bound));
  }
}

void SettingOptions::addAlias(CLI::App* cmd, std::string_view key, const std::string& flag, const std::string& help) {
  auto bound = std::make_unique<Bound>();
  bound->setting = &app::setting(key);
  bound->flag = flag;
  bound->option = cmd->add_option(flag, bound->text, help.empty() ? app::helpText(*bound->setting) : help)
                      ->type_name(typeName(*bound->setting));
  bound_.push_back(std::move(bound));
}

void SettingOptions::addList(CLI::App* cmd, std::string_view key, const std::string& flag, const std::string& help) {
  auto bound = std::make_unique<Bound>();
  bound->setting = &app::setting(key);
  bound->flag = flag;
  bound->isList = true;
  bound->option = cmd->add_option(flag, bound->text, help)->type_name("LIST");
  bound_.push_back(std::move(bound));
}

namespace {

[[noreturn]] void throwNamed(const std::string& flag, const SettingError& e) { throw UsageError(flag + " " + e.problem()); }

}  // namespace

json SettingOptions::given() const {
  json values = json::object();
  for (const auto& b : bound_) {
    if (b->isList || b->option->count() == 0) continue;
    const std::string key(b->setting->key);
    if (b->setting->type == app::SettingType::Flag) {
      values[key] = b->flagValue;
      continue;
    }
    try {
      values[key] =
          app::isRepeatable(*b->setting) ? app::valueFromTexts(*b->setting, b->texts) : app::valueFromText(*b->setting, b->text);
    } catch (const SettingError& e) {
      throwNamed(b->flag, e);
    }
  }
  return values;
}

std::vector<json> SettingOptions::list(std::string_view key) const {
  for (const auto& b : bound_) {
    if (!b->isList || b->setting->key != key || b->option->count() == 0) continue;
    std::vector<json> values;
    const std::string& text = b->text;
    for (const std::string& item : app::commaItems(text)) {
      if (item.empty()) throw UsageError(b->flag + ": empty item in '" + text + "'");
      try {
        values.push_back(app::valueFromText(*b->setting, item));
      } catch (const SettingError& e) {
        throwNamed(b->flag, e);
      }
      for (std::size_t k = 0; k + 1 < values.size(); ++k)
        if (values[k] == values.back()) throw UsageError(b->flag + ": " + item + " is listed twice");
    }
    return values;
  }
  return {};
}

void SettingOptions::applyTo(app::RefineJob& job) const {
  const json values = given();  // named: items() refers into it
  for (const auto& [key, value] : values.items()) app::applySetting(job, app::setting(key), value);
}

CLI::Option* SettingOptions::option(std::string_view key) const {
  for (const auto& b : bound_)
    if (b->setting->key == key) return b->option;
  return nullptr;
}

std::vector<std::string> SettingOptions::givenFlags() const {
  std::vector<std::string> flags;
  for (const auto& b : bound_)
    if (b->option->count() > 0) flags.push_back(b->flag);
  return flags;
}

}  // namespace radmesh::cli
