// Unit tests of common/scene.cpp and common/scene_schema.cpp: validation against the key registry,
// --set overrides, defaults, table presence and the effective-scene round trip.
#include "common/scene.h"
#include "tests/support/expect_message.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "common/scene_schema.h"
#include "tests/common/temp_dir.h"

namespace fbmr {
namespace {

using testing::expectContains;

// The InputError message of loading `toml` (with overrides), or "" if it loads.
std::string loadError(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    (void)Scene::fromString(toml, "test.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneValidation, UnknownKeyNamesFileAndKey) {
  const std::string e = loadError("[bed]\ndiameter_mm = 44\n");
  ASSERT_FALSE(e.empty()) << "expected an InputError for an unknown key";
  expectContains(e, {"test.toml", "unknown key 'bed.diameter_mm'", "diameter_m"});
}

TEST(SceneValidation, UnknownTopLevelKey) {
  const std::string e = loadError("title = \"x\"\n");
  expectContains(e, {"test.toml", "unknown key 'title'"});
}

TEST(SceneValidation, UnknownTableNamesIt) {
  const std::string e = loadError("[bogus]\nx = 1\n");
  expectContains(e, {"test.toml", "unknown table [bogus]"});
  const std::string nested = loadError("[output.pictures]\ninterval_s = 1.0\n");
  expectContains(nested, {"test.toml", "unknown table [output.pictures]"});
}

TEST(SceneValidation, RetiredSliceKeysNameTheirReplacement) {
  // Each stage had its own name for the one slice; [slice] holds it for both.
  const std::pair<const char*, const char*> renamed[] = {
      {"[average]\ngaussian_sigma_m = 1e-3\n",
       "test.toml: average.gaussian_sigma_m was renamed: set slice.gaussian_sigma_m instead"},
      {"[average]\ntophat_halfwidth_m = 1e-3\n",
       "test.toml: average.tophat_halfwidth_m was renamed: set slice.tophat_halfwidth_m instead"},
      {"[average]\nslice_centre_y_m = 0.0\n",
       "test.toml: average.slice_centre_y_m was renamed: set slice.centre_y_m instead"},
      {"[mr]\nslice_sigma_m = 1e-3\n", "test.toml: mr.slice_sigma_m was renamed: set slice.gaussian_sigma_m instead"},
      {"[mr]\nslice_halfwidth_m = 1e-3\n",
       "test.toml: mr.slice_halfwidth_m was renamed: set slice.tophat_halfwidth_m instead"},
      {"[mr]\nslice_centre_y_m = 0.0\n", "test.toml: mr.slice_centre_y_m was renamed: set slice.centre_y_m instead"}};
  for (const auto& [toml, message] : renamed) {
    const std::string e = loadError(toml);
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    expectContains(e, {message});
  }
  expectContains(loadError("", {"mr.slice_sigma_m=1e-3"}),
                 {"--set: mr.slice_sigma_m was renamed: set slice.gaussian_sigma_m instead"});
  // The new keys are read where the old ones were.
  const Scene s = Scene::fromString("[slice]\ngaussian_sigma_m = 2e-3\n", "test.toml", {"slice.centre_y_m=1e-4"});
  EXPECT_EQ(s.getDouble("slice.gaussian_sigma_m"), 2e-3);
  EXPECT_EQ(s.getDouble("slice.centre_y_m"), 1e-4);
  EXPECT_EQ(s.getDouble("slice.tophat_halfwidth_m"), 2.5e-3);
}

TEST(SceneValidation, StringForANumberIsWrongType) {
  const std::string e = loadError("[bed]\ndiameter_m = \"wide\"\n");
  expectContains(e, {"test.toml", "bed.diameter_m", "\"wide\"", "must be a number"});
}

TEST(SceneValidation, FloatForAnIntegerIsWrongType) {
  const std::string e = loadError("[particles]\ncount = 3.5\n");
  expectContains(e, {"test.toml", "particles.count", "3.5", "must be an integer"});
}

TEST(SceneValidation, IntegerForARealIsAccepted) {
  Scene s = Scene::fromString("[run]\nduration_s = 2\n", "test.toml");
  EXPECT_EQ(s.getDouble("run.duration_s"), 2.0);
}

TEST(SceneValidation, BoolForAStringIsWrongType) {
  const std::string e = loadError("[motion]\nkind = true\n");
  expectContains(e, {"motion.kind", "must be a string"});
}

TEST(SceneValidation, OutOfRangeNamesKeyValueAndRange) {
  const std::string e = loadError("[contact]\npoisson_ratio = 0.7\n");
  ASSERT_FALSE(e.empty()) << "expected an InputError for poisson_ratio = 0.7";
  expectContains(e, {"test.toml", "contact.poisson_ratio = 0.7: must be in [0, 0.5)"});
  // The open end of the interval is excluded, the closed one included.
  expectContains(loadError("[contact]\npoisson_ratio = 0.5\n"), {"must be in [0, 0.5)"});
  EXPECT_EQ(loadError("[contact]\npoisson_ratio = 0.0\n"), "");
  expectContains(loadError("[bed]\ndiameter_m = 0.0\n"), {"bed.diameter_m = 0.0: must be in (0, inf"});
  expectContains(loadError("[particles]\ncount = 0\n"), {"particles.count = 0: must be in [1, 1e+09]"});
}

TEST(SceneValidation, NanIsRejected) {
  expectContains(loadError("[motion]\nvelocity_m_s = nan\n"), {"motion.velocity_m_s", "not nan"});
}

TEST(SceneValidation, ChoiceNotInListNamesTheChoices) {
  const std::string e = loadError("[motion]\nkind = \"fluid\"\n");
  expectContains(e, {"test.toml", "motion.kind = \"fluid\"", "must be one of dem, kinematic"});
}

TEST(SceneValidation, TomlSyntaxErrorGivesFileLineColumn) {
  const std::string e = loadError("[bed]\ndiameter_m = 0.044\nheight_m = = 1\n");
  ASSERT_FALSE(e.empty()) << "expected an InputError for a syntax error";
  EXPECT_TRUE(std::regex_search(e, std::regex("^test\\.toml:3:[0-9]+: ")))
      << "expected a 'test.toml:3:COL: ' prefix\n  actual message: " << e;
}

TEST(SceneValidation, RequiredKeyMissingWhenItsTableIsPresent) {
  const std::string e = loadError("[particles]\ndiameter_m = 1e-3\n");
  expectContains(e, {"test.toml", "missing required key particles.count"});
  // Without the table the scene loads, but reading the key names it.
  Scene s = Scene::fromString("", "test.toml");
  try {
    (void)s.getInt("particles.count");
    ADD_FAILURE() << "expected an InputError reading the missing required particles.count";
  } catch (const InputError& err) {
    expectContains(err.what(), {"test.toml", "missing required key particles.count"});
  }
}

TEST(SceneDefaults, AbsentKeysGiveSchemaDefaults) {
  Scene s = Scene::fromString("[particles]\ncount = 10\n", "test.toml");
  EXPECT_EQ(s.getInt("particles.count"), 10);
  EXPECT_TRUE(s.isSet("particles.count"));
  EXPECT_FALSE(s.isSet("bed.diameter_m"));
  EXPECT_EQ(s.getDouble("bed.diameter_m"), 0.044);
  EXPECT_EQ(s.getDouble("particles.diameter_m"), 1.2e-3);
  EXPECT_EQ(s.getInt("particles.seed"), 1);
  EXPECT_EQ(s.getString("motion.kind"), "dem");
  EXPECT_EQ(s.getBool("mr.t2star"), true);
  EXPECT_EQ(s.getInt("map.nx"), 64);
  EXPECT_EQ(s.getDouble("map.pixel_x_m"), 0.94e-3);
  EXPECT_EQ(s.getDouble("output.frames.interval_s"), 0.01);
  EXPECT_EQ(s.getDouble("slice.gaussian_sigma_m"), 1.165e-3);
  EXPECT_EQ(s.source(), "test.toml");
  EXPECT_EQ(s.where("mr.averages"), "test.toml: mr.averages");
}

TEST(SceneDefaults, UndeclaredKeyOrWrongGetterIsALogicError) {
  Scene s = Scene::fromString("", "test.toml");
  EXPECT_THROW((void)s.getDouble("bed.nonexistent_m"), std::logic_error);
  EXPECT_THROW((void)s.getInt("bed.diameter_m"), std::logic_error);
}

TEST(SceneTables, HasTableForPresentAbsentAndEmptyTables) {
  Scene s =
      Scene::fromString("[fluid]\ndrag = \"wen_yu\"\n[gravity]\n[output.frames]\ninterval_s = 0.02\n", "test.toml");
  EXPECT_TRUE(s.hasTable("fluid"));
  EXPECT_TRUE(s.hasTable("gravity")) << "an empty table is present";
  EXPECT_TRUE(s.hasTable("output.frames"));
  EXPECT_TRUE(s.hasTable("output")) << "the parent of a present table is present";
  EXPECT_FALSE(s.hasTable("mr"));
  EXPECT_FALSE(s.hasTable("contact"));
  EXPECT_EQ(s.getString("fluid.drag"), "wen_yu");
  EXPECT_EQ(s.getDouble("gravity.acceleration_m_s2"), 9.81);
}

TEST(SceneOverrides, SetOverridesEachType) {
  Scene s =
      Scene::fromString("[particles]\ncount = 10\n[run]\nduration_s = 1.0\n", "test.toml",
                        {"particles.count=500", "run.duration_s=0.2", "mr.t2star=false", "motion.field=gulf_stream",
                         "output.frames.interval_s=0.02", "contact.model=\"hertz_tsuji\""});
  EXPECT_EQ(s.getInt("particles.count"), 500);
  EXPECT_EQ(s.getDouble("run.duration_s"), 0.2);
  EXPECT_EQ(s.getBool("mr.t2star"), false);
  EXPECT_EQ(s.getString("motion.field"), "gulf_stream");
  EXPECT_EQ(s.getDouble("output.frames.interval_s"), 0.02);
  EXPECT_EQ(s.getString("contact.model"), "hertz_tsuji") << "quotes around a --set string are removed";
  // A --set key switches its table on, like the file would.
  EXPECT_TRUE(s.hasTable("mr"));
  EXPECT_TRUE(s.hasTable("output.frames"));
  EXPECT_TRUE(s.hasTable("output"));
  EXPECT_TRUE(s.isSet("output.frames.interval_s"));
}

TEST(SceneOverrides, LaterSetWins) {
  Scene s = Scene::fromString("", "test.toml", {"run.duration_s=0.2", "run.duration_s=0.3"});
  EXPECT_EQ(s.getDouble("run.duration_s"), 0.3);
}

TEST(SceneOverrides, BadSetIsAnInputError) {
  expectContains(loadError("", {"run.duration_s"}), {"--set run.duration_s", "expected table.key=value"});
  expectContains(loadError("", {"=1"}), {"expected table.key=value"});
  expectContains(loadError("", {"run.bogus_s=1"}), {"--set", "unknown key 'run.bogus_s'", "duration_s"});
  expectContains(loadError("", {"run.duration_s=abc"}), {"--set", "run.duration_s = 'abc'", "must be a number"});
  expectContains(loadError("", {"run.duration_s="}), {"run.duration_s = ''", "must be a number"});
  expectContains(loadError("", {"particles.count=1.5"}), {"particles.count = '1.5'", "must be an integer"});
  expectContains(loadError("", {"mr.t2star=yes"}), {"mr.t2star = 'yes'", "must be true or false"});
  expectContains(loadError("", {"contact.poisson_ratio=0.7"}),
                 {"--set", "contact.poisson_ratio = 0.7: must be in [0, 0.5)"});
  expectContains(loadError("", {"motion.kind=fluid"}), {"must be one of dem, kinematic"});
}

// Reads every key of every present table from both scenes and expects identical values.
void expectSameValues(const Scene& a, const Scene& b) {
  for (const auto& spec : sceneSchema()) {
    const std::string table = spec.key.substr(0, spec.key.rfind('.'));
    ASSERT_EQ(a.hasTable(table), b.hasTable(table)) << "table " << table;
    if (!a.hasTable(table)) continue;
    ASSERT_EQ(a.isSet(spec.key) || spec.fallback.has_value(), b.isSet(spec.key) || spec.fallback.has_value())
        << spec.key;
    if (!a.isSet(spec.key) && !spec.fallback) continue;
    switch (spec.type) {
      case ValueType::real:
        EXPECT_EQ(a.getDouble(spec.key), b.getDouble(spec.key)) << spec.key;
        break;
      case ValueType::integer:
        EXPECT_EQ(a.getInt(spec.key), b.getInt(spec.key)) << spec.key;
        break;
      case ValueType::boolean:
        EXPECT_EQ(a.getBool(spec.key), b.getBool(spec.key)) << spec.key;
        break;
      case ValueType::text:
        EXPECT_EQ(a.getString(spec.key), b.getString(spec.key)) << spec.key;
        break;
    }
  }
}

TEST(SceneEffectiveToml, RoundTripsAndIncludesSetValues) {
  const std::string toml =
      "[bed]\ndiameter_m = 0.044\n"
      "[particles]\ncount = 30250\ndiameter_spread = 0.05\nfrom_file = \"a \\\"quoted\\\" path.h5\"\n"
      "[motion]\nkind = \"kinematic\"\nfield = \"pulsed\"\nvelocity_m_s = -0.123456789012345\n"
      "[contact]\npoisson_ratio = 0.33\n"
      "[gravity]\n"
      "[mr]\naverages = 4\nt2star = false\n";
  Scene a = Scene::fromString(toml, "test.toml",
                              {"run.duration_s=0.2", "output.frames.interval_s=0.003", "mr.seed=7", "fluid.drag=wen_yu",
                               "particles.diameter_m=1.1e-3"});
  const std::string effective = a.effectiveToml();
  Scene b = Scene::fromString(effective, "effective.toml");
  expectSameValues(a, b);
  // --set values are in the effective scene, not just the file's.
  EXPECT_EQ(b.getDouble("run.duration_s"), 0.2);
  EXPECT_EQ(b.getDouble("output.frames.interval_s"), 0.003);
  EXPECT_EQ(b.getInt("mr.seed"), 7);
  EXPECT_EQ(b.getString("fluid.drag"), "wen_yu");
  EXPECT_EQ(b.getDouble("particles.diameter_m"), 1.1e-3);
  EXPECT_EQ(b.getString("particles.from_file"), "a \"quoted\" path.h5");
  EXPECT_EQ(b.getDouble("motion.velocity_m_s"), -0.123456789012345);
  expectContains(effective, {"[run]\n", "duration_s = 0.2\n", "[output.frames]\n", "interval_s = 0.003\n", "[fluid]\n",
                             "drag = \"wen_yu\"\n", "seed = 7\n"});
  // Defaults of present tables are written out; absent tables stay absent.
  EXPECT_TRUE(b.isSet("contact.youngs_modulus_pa"));
  EXPECT_EQ(b.getDouble("contact.youngs_modulus_pa"), 1.2e8);
  EXPECT_FALSE(b.hasTable("integration"));
  // A second round trip is a fixed point (apart from the source line).
  const std::string again = b.effectiveToml();
  EXPECT_EQ(effective.substr(effective.find('\n')), again.substr(again.find('\n')));
}

// TOML forbids raw control characters in a string: a text value holding them (a path from --set)
// is written escaped, so the stored effective scene reads back to the same bytes.
TEST(SceneEffectiveToml, ControlCharactersInATextValueRoundTrip) {
  const std::string path = std::string("bed\x01\x1f\x7f\ttab\nline\\.h5");
  Scene a = Scene::fromString("[particles]\ncount = 10\n", "test.toml", {"particles.from_file=" + path});
  const std::string effective = a.effectiveToml();
  EXPECT_EQ(effective.find('\x01'), std::string::npos);
  expectContains(effective, {"from_file = \"bed\\u0001\\u001F\\u007F\\u0009tab\\u000Aline\\\\.h5\"\n"});
  EXPECT_EQ(Scene::fromString(effective, "effective.toml").getString("particles.from_file"), path);
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ScenePresets, APresetReplacesTheScenesKeysAndSetReplacesThePresets) {
  testing::TempDir dir;
  writeText(dir.file("scene.toml"), "[run]\nduration_s = 5.0\nsettle_s = 0.5\n[mr]\naverages = 32\n");
  writeText(dir.file("fast.toml"), "[run]\nsettle_s = 1.0\n[mr]\naverages = 4\n");
  const Scene s = Scene::load(dir.file("scene.toml"), {"mr.averages=2"}, {dir.file("fast.toml")});
  EXPECT_EQ(s.getDouble("run.duration_s"), 5.0);  // the scene's, untouched by the preset
  EXPECT_EQ(s.getDouble("run.settle_s"), 1.0);    // the preset's
  EXPECT_EQ(s.getInt("mr.averages"), 2);          // --set comes last
  // The effective scene records the preset's values.
  const Scene again = Scene::fromString(s.effectiveToml(), "effective.toml");
  EXPECT_EQ(again.getDouble("run.settle_s"), 1.0);
}

TEST(ScenePresets, APresetCanSwitchAnEffectOn) {
  testing::TempDir dir;
  writeText(dir.file("scene.toml"), "[run]\nduration_s = 1.0\n");
  writeText(dir.file("mr.toml"), "[mr]\naverages = 3\n");
  EXPECT_FALSE(Scene::load(dir.file("scene.toml")).hasTable("mr"));
  EXPECT_TRUE(Scene::load(dir.file("scene.toml"), {}, {dir.file("mr.toml")}).hasTable("mr"));
}

TEST(ScenePresets, ErrorsNameThePresetFile) {
  testing::TempDir dir;
  writeText(dir.file("scene.toml"), "[run]\nduration_s = 1.0\n");
  writeText(dir.file("bad.toml"), "[mr]\naverages = 0\n");
  writeText(dir.file("typo.toml"), "[mr]\naverage = 3\n");
  writeText(dir.file("empty.toml"), "# nothing\n");
  auto error = [&](const std::string& preset) {
    return testing::messageOf<InputError>([&] { (void)Scene::load(dir.file("scene.toml"), {}, {preset}); });
  };
  expectContains(error(dir.file("bad.toml")), {"bad.toml", "mr.averages"});
  expectContains(error(dir.file("typo.toml")), {"typo.toml", "unknown key 'mr.average'"});
  expectContains(error(dir.file("empty.toml")), {"empty.toml", "holds no tables or keys"});
  expectContains(error(dir.file("missing.toml")), {"missing.toml", "cannot open preset file"});
}

TEST(SceneFiles, AnEmptyFileOrADirectoryIsNoScene) {
  testing::TempDir dir;
  writeText(dir.file("empty.toml"), "\n# only a comment\n");
  auto error = [&](const std::string& path) {
    return testing::messageOf<InputError>([&] { (void)Scene::load(path); });
  };
  expectContains(error(dir.file("empty.toml")), {"empty.toml", "holds no tables or keys"});
  std::filesystem::create_directories(dir.file("scenes"));
  expectContains(error(dir.file("scenes")), {"scenes", "is a directory"});
}

TEST(SceneChoices, AChoiceBecomesItsEnumAndAMissingNameIsAnError) {
  enum class Shape { gaussian, tophat };
  constexpr ChoiceTable<Shape, 2> both{{{"gaussian", Shape::gaussian}, {"tophat", Shape::tophat}}};
  const Scene s = Scene::fromString("[mr]\nslice = \"tophat\"\n", "test.toml");
  EXPECT_EQ(s.getChoice("mr.slice", both), Shape::tophat);
  EXPECT_EQ(nameOf(both, Shape::gaussian), "gaussian");
  // A name the schema admits but the table lacks is refused, never mapped to a default.
  constexpr ChoiceTable<Shape, 1> gaussianOnly{{{"gaussian", Shape::gaussian}}};
  expectContains(testing::messageOf<InputError>([&] { (void)s.getChoice("mr.slice", gaussianOnly); }),
                 {"test.toml: mr.slice = \"tophat\": must be one of gaussian"});
}

TEST(SceneValidation, AMisspeltKeyOrTableGetsTheNearestDeclaredName) {
  expectContains(loadError("[contact]\nfrcition = 0.2\n"),
                 {"unknown key 'contact.frcition'", "did you mean 'contact.friction'?"});
  expectContains(loadError("", {"mr.avrages=2"}), {"--set", "did you mean 'mr.averages'?"});
  expectContains(loadError("[contcat]\nfriction = 0.2\n"), {"unknown table [contcat]", "did you mean 'contact'?"});
  const std::string far = loadError("[bed]\ncolour = 1\n");
  expectContains(far, {"unknown key 'bed.colour'"});
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
}

TEST(SceneReads, KeysSetButNeverReadAreListedWithTheirSource) {
  const Scene s = Scene::fromString(
      "[bed]\ndiameter_m = 0.05\nheight_m = 0.2\n[contact]\nfriction = 0.2\n"
      "[mr]\naverages = 4\n",
      "test.toml", {"contact.poisson_ratio=0.3"});
  EXPECT_EQ(s.getDouble("bed.diameter_m"), 0.05);
  (void)s.getDouble("contact.youngs_modulus_pa");  // a default read: not set, so never listed
  const Scene copy = s;                            // a copy reads for the original
  EXPECT_EQ(copy.getDouble("bed.height_m"), 0.2);
  EXPECT_EQ(s.unreadKeys({"bed", "contact"}),
            (std::vector<std::string>{"test.toml: contact.friction", "--set: contact.poisson_ratio"}));
  EXPECT_EQ(s.unreadKeys({"bed", "contact"}, {"contact.friction"}),
            (std::vector<std::string>{"--set: contact.poisson_ratio"}));
  EXPECT_EQ(s.unreadKeys({"mr"}), (std::vector<std::string>{"test.toml: mr.averages"}));
  (void)s.getInt("mr.averages");
  EXPECT_TRUE(s.unreadKeys({"mr"}).empty());
  EXPECT_TRUE(s.unreadKeys({"m"}).empty()) << "a table is matched whole, not as a prefix";
}

TEST(SceneReads, ConsultedListsEveryQuestionAndTheTablesAnswers) {
  const Scene s = Scene::fromString("[bed]\ndiameter_m = 0.05\n[mr]\naverages = 4\n", "test.toml");
  EXPECT_TRUE(s.consulted().empty());
  (void)s.getDouble("bed.diameter_m");
  (void)s.getDouble("contact.youngs_modulus_pa");  // a default: its value was still asked for
  EXPECT_FALSE(s.isSet("particles.from_file"));    // a presence: what the run does may hang on it
  const Scene copy = s;                            // a copy asks for the original
  EXPECT_TRUE(copy.hasTable("mr"));
  EXPECT_FALSE(copy.hasTable("fluid"));
  EXPECT_EQ(s.consulted(),
            (std::vector<std::string>{"key bed.diameter_m", "key contact.youngs_modulus_pa", "key particles.from_file",
                                      "table fluid absent", "table mr present"}));
}

}  // namespace
}  // namespace fbmr
