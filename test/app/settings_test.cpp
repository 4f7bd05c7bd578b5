// The settings schema: its table is consistent, values parse and are refused the same way from
// text (command line) and JSON (manifest), and its ranges are the solver's.
#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "app/manifest.h"
#include "app/settings.h"
#include "core/error.h"
#include "solver/options.h"

namespace radmesh::app {
namespace {

using nlohmann::json;

TEST(SettingsSchema, KeysAndFlagsAreUniqueAndTheFlagSpellsTheKey) {
  std::set<std::string_view> keys, flags;
  for (const Setting& s : allSettings()) {
    EXPECT_TRUE(keys.insert(s.key).second) << s.key;
    EXPECT_TRUE(flags.insert(s.flag).second) << s.flag;
    std::string expected = "--" + std::string(s.key);
    for (char& c : expected) c = c == '_' ? '-' : c;
    EXPECT_EQ(s.flag, expected) << "a flag is its key with '-': scripts move between the two";
    EXPECT_FALSE(s.help.empty()) << s.key;
  }
  for (auto key : manifestKeys()) EXPECT_NE(findSetting(key), nullptr) << key;
}

TEST(SettingsSchema, EveryDefaultPassesItsOwnCheckAndRoundTripsThroughAJob) {
  for (const Setting& s : allSettings()) {
    const json d = defaultValue(s);
    EXPECT_EQ(valueProblem(s, d), "") << s.key << " default " << d.dump();
    if (!s.set || d.is_null()) continue;
    RefineJob job;
    applySetting(job, s, d);
    EXPECT_EQ(s.get(job), d) << s.key;
  }
}

TEST(SettingsSchema, TextAndJsonGiveTheSameValueAndTheSameRefusal) {
  const Setting& rays = setting("rays");
  EXPECT_EQ(valueFromText(rays, "2e6"), json(2000000));
  EXPECT_EQ(checkedValue(rays, json(2e6)), json(2000000)) << "JSON writes 2e6 as a float";
  EXPECT_TRUE(checkedValue(rays, json(2e6)).is_number_integer());
  for (const char* bad : {"2.5e0", "2e4x", "-1e3", "", "0x10"}) EXPECT_THROW(valueFromText(rays, bad), SettingError) << bad;

  const Setting& samples = setting("samples");
  std::string fromText, fromJson;
  try {
    valueFromText(samples, "1");
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "samples");
    fromText = e.problem();
  }
  try {
    checkedValue(samples, json(1));
  } catch (const SettingError& e) {
    fromJson = e.problem();
  }
  EXPECT_EQ(fromText, "must be between 2 and 1024 (got 1)");
  EXPECT_EQ(fromJson, fromText);
  EXPECT_THROW(valueFromText(samples, "2.5"), SettingError);
  EXPECT_THROW(checkedValue(samples, json(2.5)), SettingError);

  const Setting& eps = setting("eps");
  EXPECT_THROW(valueFromText(eps, "0"), SettingError) << "eps > 0, not >= 0";
  EXPECT_THROW(valueFromText(eps, "nan"), SettingError);
  EXPECT_THROW(valueFromText(eps, "inf"), SettingError);
  EXPECT_EQ(valueFromText(eps, "1e-4"), json(1e-4));
  EXPECT_EQ(checkedValue(eps, json(nullptr)), json(nullptr)) << "null: the oracle's default";
  EXPECT_THROW(checkedValue(setting("samples"), json(nullptr)), SettingError);

  EXPECT_EQ(valueFromText(setting("oracle"), "power"), json("power"));
  EXPECT_THROW(valueFromText(setting("oracle"), "Power"), SettingError) << "names are case-sensitive";
  EXPECT_EQ(valueFromText(setting("outputs"), "ply,obj"), json::array({"ply", "obj"}));
  EXPECT_THROW(valueFromText(setting("outputs"), "ply,"), SettingError) << "a trailing comma is an empty item";
  EXPECT_THROW(valueFromText(setting("outputs"), "stl"), SettingError);
  EXPECT_EQ(valueFromText(setting("discretisation_lines"), "-1"), json(-1));
  EXPECT_THROW(valueFromText(setting("discretisation_lines"), "-2"), SettingError);
}

TEST(SettingsSchema, NamedColoursParseOneItemPerOccurrenceAndAreRefusedTheSameWayEverywhere) {
  const Setting& emission = setting("emission");
  EXPECT_TRUE(isRepeatable(emission));
  EXPECT_EQ(valueFromText(emission, "Lamp=10,10,10"), json({{"Lamp", {10.0, 10.0, 10.0}}}));
  EXPECT_EQ(valueFromText(emission, "Lamp=2"), json({{"Lamp", {2.0, 2.0, 2.0}}})) << "one number is grey";
  EXPECT_EQ(valueFromText(emission, "a=b=1,2,3"), json({{"a=b", {1.0, 2.0, 3.0}}})) << "split at the last '='";
  EXPECT_EQ(valueFromText(emission, "=1,1,1"), json({{"", {1.0, 1.0, 1.0}}})) << "Blender's unnamed material";
  const std::vector<std::string> two{"a=1,1,1", "b=0,0.5,1"};
  EXPECT_EQ(valueFromTexts(emission, two), json({{"a", {1.0, 1.0, 1.0}}, {"b", {0.0, 0.5, 1.0}}}));
  const std::vector<std::string> twice{"a=1,1,1", "a=2,2,2"};
  EXPECT_THROW(valueFromTexts(emission, twice), SettingError);
  for (const char* bad : {"Lamp", "Lamp=", "Lamp=1,2", "Lamp=1,2,3,4", "Lamp=1,,3", "Lamp=x,1,1", "Lamp=inf,1,1", "Lamp=-1,0,0"})
    EXPECT_THROW(valueFromText(emission, bad), SettingError) << bad;

  // The manifest's form: an object of colours; a grey number is normalised to three channels.
  EXPECT_EQ(checkedValue(emission, json({{"Lamp", 3}})), json({{"Lamp", {3, 3, 3}}}));
  std::string fromText, fromJson;
  try {
    valueFromText(emission, "Lamp=-1,0,0");
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "emission");
    fromText = e.problem();
  }
  try {
    checkedValue(emission, json({{"Lamp", {-1, 0, 0}}}));
  } catch (const SettingError& e) {
    fromJson = e.problem();
  }
  EXPECT_EQ(fromJson, "for 'Lamp' must have each channel between 0 and 1e20 (got [-1,0,0])");
  EXPECT_NE(fromText.find("for 'Lamp' must have each channel between 0 and 1e20"), std::string::npos) << fromText;
  for (const json& bad : {json("Lamp=1,1,1"), json::array({"Lamp", 1}), json({{"Lamp", {1, 1}}}), json({{"Lamp", "red"}})})
    EXPECT_THROW(checkedValue(emission, bad), SettingError) << bad.dump();

  RefineJob job;
  applySetting(job, emission, json({{"b", {1, 2, 3}}, {"a", 1}}));
  ASSERT_EQ(job.lighting.emission.size(), 2u);
  EXPECT_EQ(job.lighting.emission[0].material, "a");  // JSON objects are ordered by key: deterministic
  EXPECT_EQ(job.lighting.emission[1].radiance, Rgb(1, 2, 3));
  EXPECT_EQ(emission.get(job), json({{"a", {1.0, 1.0, 1.0}}, {"b", {1.0, 2.0, 3.0}}}));
}

TEST(SettingsSchema, CommaItemsKeepEveryItemEmptyOnesIncluded) {
  using V = std::vector<std::string>;
  EXPECT_EQ(app::commaItems("ply,obj,glb"), (V{"ply", "obj", "glb"}));
  EXPECT_EQ(app::commaItems("0.5"), (V{"0.5"}));
  // Empty items stay, so each caller can refuse them with its own message.
  EXPECT_EQ(app::commaItems(""), (V{""}));
  EXPECT_EQ(app::commaItems("a,,b,"), (V{"a", "", "b", ""}));
  EXPECT_EQ(app::commaItems(",a"), (V{"", "a"}));
}

TEST(SettingsSchema, ColourIsThreeChannelsOrOneGreyFromTextAndJsonAlike) {
  const Setting& sky = setting("sky");
  EXPECT_FALSE(isRepeatable(sky));
  EXPECT_EQ(valueFromText(sky, "1,0.5,0"), json({1.0, 0.5, 0.0}));
  EXPECT_EQ(valueFromText(sky, "2"), json({2.0, 2.0, 2.0}));
  EXPECT_EQ(checkedValue(sky, json(2)), json({2, 2, 2}));
  EXPECT_EQ(checkedValue(sky, json({1, 2, 3})), json({1, 2, 3}));
  for (const char* bad : {"", "1,2", "1,2,3,4", "a,b,c", "1,,3", "-1,0,0", "nan", "1,inf,1", "2e20", "1, 2, 3"})
    EXPECT_THROW(valueFromText(sky, bad), SettingError) << bad;
  for (const json& bad : {json("1,1,1"), json({1, 2}), json({1, "2", 3}), json({-1, 0, 0}), json::object()})
    EXPECT_THROW(checkedValue(sky, bad), SettingError) << bad.dump();
  std::string fromText, fromJson;
  try {
    valueFromText(sky, "-1,0,0");
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "sky");
    fromText = e.problem();
  }
  try {
    checkedValue(sky, json({-1, 0, 0}));
  } catch (const SettingError& e) {
    fromJson = e.problem();
  }
  EXPECT_EQ(fromJson, "must have each channel between 0 and 1e20 (got [-1,0,0])");
  EXPECT_EQ(fromText, "must have each channel between 0 and 1e20 (got [-1.0,0.0,0.0])");
  RefineJob job;
  applySetting(job, sky, json({0.25, 0.5, 1}));
  EXPECT_EQ(job.lighting.sky, Rgb(0.25, 0.5, 1));
  EXPECT_NE(helpText(sky).find("default 0,0,0"), std::string::npos) << helpText(sky);
}

TEST(SettingsSchema, ApplyingSettingsFillsTheTypedJob) {
  RefineJob job;
  applySetting(job, setting("oracle"), "smooth");
  applySetting(job, setting("samples"), 4);
  applySetting(job, setting("rays"), json(3e4));
  applySetting(job, setting("min_area"), 1e-3);
  applySetting(job, setting("max_faces"), 500);
  EXPECT_TRUE(std::holds_alternative<SmoothOracle>(job.solver.oracle));
  EXPECT_EQ(job.solver.kernelSamples, 4);
  EXPECT_EQ(job.solver.monteCarlo.rays, 30000u);
  EXPECT_EQ(job.solver.minArea, 1e-3);
  ASSERT_TRUE(job.maxFaces.has_value());
  EXPECT_EQ(*job.maxFaces, 500u);
  applySetting(job, setting("max_faces"), nullptr);
  EXPECT_FALSE(job.maxFaces.has_value());
  EXPECT_EQ(job.tonemap, ToneCurve::Shoulder) << "the hue-preserving curve is the default";
  applySetting(job, setting("tonemap"), "clip");
  EXPECT_EQ(job.tonemap, ToneCurve::Clip);
  EXPECT_EQ(valueFromText(setting("tonemap"), "shoulder"), json("shoulder"));
  EXPECT_THROW(valueFromText(setting("tonemap"), "aces"), SettingError);
}

TEST(SettingsSchema, TonemapIsABatchSettingAndItsHelpListsTheCurves) {
  bool inManifest = false;
  for (auto key : manifestKeys()) inManifest = inManifest || key == "tonemap";
  EXPECT_TRUE(inManifest);
  const std::string help = helpText(setting("tonemap"));
  EXPECT_NE(help.find("one of shoulder, clip"), std::string::npos) << help;
  EXPECT_NE(help.find("default shoulder"), std::string::npos) << help;
}

// The schema refuses exactly what the solver's validate() refuses, at both ends of each range:
// the two must not drift apart (a value the schema lets through would fail after the reference).
TEST(SettingsSchema, RangesAreTheSolversRanges) {
  struct Probe {
    const char* key;
    double lowestValid, highestValid, below, above;
  };
  for (const Probe& p :
       {Probe{"samples", 2, 1024, 1, 1025}, Probe{"rays", 1, 1e10, 0, 1e10 + 1}, Probe{"iterations", 1, 1000, 0, 1001},
        Probe{"average", 0, 1000, -1, 1001}, Probe{"min_area", 1e-8, 1, 0.99e-8, 1.01}, Probe{"max_depth", 0, 24, -1, 25},
        Probe{"threads", 0, 1024, -1, 1025}, Probe{"sky_rays", 1, 1e6, 0, 1e6 + 1},
        Probe{"rays_per_leaf", 0, 1e6, -1, 1e6 + 1}}) {
    const Setting& s = setting(p.key);
    auto solverAccepts = [&](double x) {
      RefineJob job;
      if (x < 0 && s.type == SettingType::Count) return false;
      const json v = s.type == SettingType::Real ? json(x) : json(static_cast<long long>(x));
      if (!valueProblem(s, v).empty()) return false;
      s.set(job, v);
      try {
        validate(job.solver);
        return true;
      } catch (const std::exception&) {
        return false;
      }
    };
    EXPECT_TRUE(solverAccepts(p.lowestValid)) << p.key;
    EXPECT_TRUE(solverAccepts(p.highestValid)) << p.key;
    EXPECT_FALSE(solverAccepts(p.below)) << p.key;
    EXPECT_FALSE(solverAccepts(p.above)) << p.key;
    const json below = s.type == SettingType::Real ? json(p.below) : json(static_cast<long long>(p.below));
    EXPECT_NE(valueProblem(s, below), "") << p.key << ": the schema must refuse it itself";
  }
}

TEST(Manifest, ABadValueIsAnInputErrorNamingFileEntryKeyAndTheSchemasProblem) {
  try {
    parseManifest(R"({"scenes": [{"scene": "a.obj"}, {"scene": "b.obj", "samples": 1}]})", "m.json", "", true);
    FAIL() << "accepted samples 1";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: scenes[1]: 'samples' must be between 2 and 1024 (got 1)");
  }
  const Manifest m = parseManifest(R"({"defaults": {"rays": 2e4}, "scenes": ["x.obj"]})", "m.json", "", true);
  EXPECT_TRUE(m.defaults["rays"].is_number_integer());
  const Manifest lit = parseManifest(
      R"({"defaults": {"sky": 1}, "scenes": [{"scene": "x.obj", "emission": {"Lamp": [10, 10, 10]}}]})", "m.json", "", true);
  EXPECT_EQ(lit.defaults["sky"], json({1, 1, 1}));
  EXPECT_EQ(lit.scenes[0].settings["emission"], json({{"Lamp", {10, 10, 10}}}));
  try {
    parseManifest(R"({"scenes": [{"scene": "x.obj", "sky": [1, 1]}]})", "m.json", "", true);
    FAIL() << "accepted a two-channel sky";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: scenes[0]: 'sky' must be a colour [r, g, b] (or one number for grey) (got [1,1])");
  }
  EXPECT_THROW(parseManifest(R"({"defaults": {"reference_probes": 100}, "scenes": []})", "m.json", "", true), InputError)
      << "a schema setting that is not a manifest key is still unknown there";
}

TEST(Manifest, LightmapAndTexelSizeAreKeysCheckedByTheSchema) {
  const Manifest m =
      parseManifest(R"({"defaults": {"lightmap": true}, "scenes": [{"scene": "x.obj", "texel_size": 2.5}]})", "m.json", "", true);
  EXPECT_EQ(m.defaults["lightmap"], true);
  EXPECT_EQ(m.scenes.at(0).settings["texel_size"], 2.5);
  try {
    parseManifest(R"({"scenes": [{"scene": "x.obj", "lightmap": "yes"}]})", "m.json", "", true);
    FAIL() << "accepted lightmap \"yes\"";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: scenes[0]: 'lightmap' must be true or false (got \"yes\")");
  }
  try {
    parseManifest(R"({"defaults": {"texel_size": -1}, "scenes": []})", "m.json", "", true);
    FAIL() << "accepted texel_size -1";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "m.json: defaults: 'texel_size' must be >= 0 (got -1)");
  }
  // Default: no lightmap (a default job has no atlas path).
  EXPECT_EQ(defaultValue(setting("lightmap")), false);
}

}  // namespace
}  // namespace radmesh::app
