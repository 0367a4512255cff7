#include "cliffhop/planner/scenario_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cliffhop/core/error.hpp"

namespace cliffhop::planner {
namespace {

using ::testing::HasSubstr;

// The InputError that parsing \p yaml raises; fails the test when none is raised.
InputError errorOf(const std::string& yaml) {
  try {
    (void)parseScenario(yaml, "test.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return InputError("none");
}

std::string dump(const Scenario& s) { return toJson(s).dump(); }

TEST(ScenarioIo, EmptyFileGivesTheDefaults) {
  EXPECT_EQ(dump(parseScenario("", "empty.yaml")), dump(defaultScenario()));
  EXPECT_EQ(dump(parseScenario("# only a comment\n", "c.yaml")), dump(defaultScenario()));
}

TEST(ScenarioIo, SubsetOverridesKeepTheRest) {
  const Scenario s = parseScenario("robot:\n  mass_kg: 4.5\n  thruster: {isp_s: 260}\n");
  EXPECT_DOUBLE_EQ(s.robot.mass, 4.5);
  EXPECT_DOUBLE_EQ(s.robot.thruster.isp, 260.0);
  const Scenario d = defaultScenario();
  EXPECT_DOUBLE_EQ(s.robot.thruster.thrust_max, d.robot.thruster.thrust_max);
  EXPECT_DOUBLE_EQ(s.robot.diameter, d.robot.diameter);
  EXPECT_EQ(s.formation.positions, d.formation.positions);
}

TEST(ScenarioIo, WrongTypeNamesKeyAndLine) {
  const InputError e = errorOf("name: x\nrobot:\n  mass_kg: heavy\n");
  EXPECT_EQ(e.key(), "robot.mass_kg");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_THAT(e.what(), HasSubstr("test.yaml:3: 'robot.mass_kg' expected a number, got 'heavy'"));

  EXPECT_THAT(errorOf("formation: {robots: 2.5}\n").what(), HasSubstr("expected a whole number"));
  EXPECT_THAT(errorOf("robot: 3\n").what(), HasSubstr("'robot' expected a mapping"));
  EXPECT_THAT(errorOf("microspines: {tip_radius_m: 1.2e-5}\n").what(),
              HasSubstr("expected a range [low, high]"));
  EXPECT_THAT(errorOf("tethers: {topology: triangle}\n").what(),
              HasSubstr("must be one of star, chain, ring, edges, got 'triangle'"));
}

TEST(ScenarioIo, OutOfRangeValuesAreRejected) {
  InputError e = errorOf("robot:\n  mass_kg: -3\n");
  EXPECT_EQ(e.key(), "robot.mass_kg");
  EXPECT_EQ(e.line(), 2);
  EXPECT_THAT(e.what(), HasSubstr("must be > 0 kg, got -3"));

  e = errorOf("microspines:\n  tip_radius_m: [0, 2.5e-5]\n");
  EXPECT_EQ(e.key(), "microspines.tip_radius_m");
  EXPECT_THAT(e.what(), HasSubstr("must be > 0 m, got 0"));

  e = errorOf("microspines:\n  friction: [0.15, 1.5]\n");
  EXPECT_EQ(e.key(), "microspines.friction");
  EXPECT_THAT(e.what(), HasSubstr("must be in (0, 1], got 1.5"));

  e = errorOf("formation: {robots: 9}\n");
  EXPECT_THAT(e.what(), HasSubstr("'formation.robots' must be in [2, 8], got 9"));

  e = errorOf("microspines: {loading_angle_deg: [8, 3.5]}\n");
  EXPECT_THAT(e.what(), HasSubstr("has its low end above its high end"));
}

TEST(ScenarioIo, NanAndInfinityNeverPass) {
  for (const char* v : {".nan", ".NaN", "nan", ".inf", "-.inf", "inf"}) {
    const InputError e = errorOf(std::string("body:\n  surface_gravity_m_s2: ") + v + "\n");
    EXPECT_EQ(e.key(), "body.surface_gravity_m_s2") << v;
    EXPECT_EQ(e.line(), 2) << v;
    EXPECT_THAT(e.what(), HasSubstr("must be > 0")) << v;
  }
  // Also inside lists.
  EXPECT_EQ(errorOf("formation:\n  robots: 2\n  positions_m: [[0, 0, 0], [1, .nan, 0]]\n").key(),
            "formation.positions_m");
}

TEST(ScenarioIo, UnknownKeysAreRejectedWithASuggestion) {
  InputError e = errorOf("robot:\n  diameter_m: 0.3\n  mass_kgg: 3\n");
  EXPECT_EQ(e.key(), "robot.mass_kgg");
  EXPECT_EQ(e.line(), 3);
  EXPECT_THAT(e.what(), HasSubstr("is not a known key (did you mean 'mass_kg'?)"));
  EXPECT_THAT(e.what(), HasSubstr("known keys here: mass_kg, diameter_m"));

  e = errorOf("robots: 4\n");
  EXPECT_EQ(e.key(), "robots");
  EXPECT_THAT(e.what(), HasSubstr("known keys here: name, description, body"));

  e = errorOf("microspines:\n  material:\n    youngs_modulus_pa: 1e9\n");
  EXPECT_EQ(e.key(), "microspines.material.youngs_modulus_pa");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioIo, DuplicateKeysAreRejected) {
  const InputError e = errorOf("robot:\n  mass_kg: 3\n  mass_kg: 4\n");
  EXPECT_EQ(e.key(), "robot.mass_kg");
  EXPECT_THAT(e.what(), HasSubstr("given twice"));
}

TEST(ScenarioIo, UnreadableYamlNamesTheLine) {
  const InputError e = errorOf("name: ok\nrobot: {mass_kg: [1, 2\n");
  EXPECT_THAT(e.what(), HasSubstr("test.yaml:"));
  EXPECT_THAT(e.what(), HasSubstr("is not valid YAML"));
  EXPECT_GE(e.line(), 2);
  EXPECT_THAT(errorOf("- a\n- b\n").what(), HasSubstr("a scenario must be a mapping"));
}

TEST(ScenarioIo, MissingFileAndDirectory) {
  try {
    (void)loadScenario("/no/such/scenario.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/no/such/scenario.yaml: no such scenario file");
  }
  EXPECT_THROW((void)loadScenario(std::filesystem::temp_directory_path()), InputError);
}

TEST(ScenarioIo, CrossFieldErrorsAreLocated) {
  InputError e = errorOf("name: x\nmicrospines:\n  capacity_n: [1, 2]\n  capacity_mean_n: 2.5\n");
  EXPECT_EQ(e.key(), "microspines.capacity_mean_n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_THAT(e.what(), HasSubstr("must lie within capacity_n [1, 2] N, got 2.5"));

  e = errorOf("formation:\n  robots: 3\n  positions_m: [[0, 0, 0], [2, 0, 0]]\n");
  EXPECT_EQ(e.key(), "formation.positions_m");
  EXPECT_EQ(e.line(), 3);
  EXPECT_THAT(e.what(), HasSubstr("lists 2 positions but robots is 3"));

  e = errorOf("tethers:\n  topology: edges\n  edges: [[0, 1], [1, 7]]\n");
  EXPECT_EQ(e.key(), "tethers.edges");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioIo, BodyByNameOrMapping) {
  EXPECT_EQ(parseScenario("body: moon\n").body.surface_gravity, 1.624);
  EXPECT_EQ(parseScenario("body: Phobos\n").body.name, "phobos");
  const Scenario s = parseScenario("body: {name: phobos, surface_gravity_m_s2: 0.006}\n");
  EXPECT_EQ(s.body.surface_gravity, 0.006);
  EXPECT_EQ(s.body.gm, 7.087e5);  // the rest from the preset, not from Mars
  EXPECT_EQ(s.body.gravity_model, dynamics::GravityModel::kInverseSquare);

  const Scenario custom = parseScenario(
      "body: {name: europa, surface_gravity_m_s2: 1.315, gm_m3_s2: 3.2027e12, "
      "mean_radius_m: 1560.8e3}\n");
  EXPECT_EQ(custom.body.name, "europa");
  EXPECT_THAT(errorOf("body: europa\n").what(), HasSubstr("names no known body: 'europa'"));
  EXPECT_THAT(errorOf("body: {name: europa, surface_gravity_m_s2: 1.3}\n").what(),
              HasSubstr("must give gm_m3_s2"));
}

TEST(ScenarioIo, JsonRoundTripChangesNothing) {
  for (const std::string& yaml :
       {std::string(""), std::string("body: phobos\nformation: {robots: 7}\n"),
        std::string("tethers: {topology: edges, edges: [[1, 2], [2, 3], [0, 3]]}\n"
                    "formation: {robots: 3}\nrobot: {mass_kg: 2.9999999999999996}\n")}) {
    const Scenario first = parseScenario(yaml);
    const std::string json = toJson(first).dump(2);
    const Scenario second = parseScenario(json, "params.json");
    EXPECT_EQ(toJson(second).dump(), toJson(first).dump()) << yaml;
  }
}

TEST(ScenarioIo, YamlRoundTripChangesNothing) {
  const Scenario first = parseScenario("body: ceres\nformation: {robots: 5}\n");
  const std::string yaml = toYaml(first);
  EXPECT_THAT(yaml, HasSubstr("mass_kg: 3"));
  EXPECT_THAT(yaml, HasSubstr("[kg]"));  // units in the comments
  EXPECT_EQ(dump(parseScenario(yaml, "params.yaml")), dump(first));
}

TEST(ScenarioIo, TableListsEveryParameterWithItsUnit) {
  const auto rows = parameterTable(defaultScenario());
  bool found = false;
  for (const auto& r : rows) {
    if (r.key == "robot.thruster.isp_s") {
      found = true;
      EXPECT_EQ(r.unit, "s");
      EXPECT_EQ(r.value, "340.2");
      EXPECT_EQ(r.allowed, "> 0");  // the declared Bounds::positive()
    }
    if (r.key == "body.gravity_model") {
      EXPECT_EQ(r.allowed, "one of: uniform, inverse_square");
    }
    if (r.key == "formation.robots") {
      EXPECT_EQ(r.allowed, "in [2, 8]");
    }
    if (r.key == "microspines.friction") {
      EXPECT_EQ(r.allowed, "[lo, hi], lo <= hi, each in (0, 1]");
    }
    EXPECT_FALSE(r.allowed.empty()) << r.key;
    EXPECT_FALSE(r.doc.empty()) << r.key;
  }
  EXPECT_TRUE(found);
}

TEST(ScenarioIo, EveryExampleLoads) {
  const std::filesystem::path dir = std::filesystem::path(CLIFFHOP_SOURCE_DIR) / "examples";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    EXPECT_NO_THROW((void)loadScenario(entry.path())) << entry.path();
  }
  EXPECT_GE(count, 4);
}

TEST(ScenarioIo, PaperExampleIsTheDefault) {
  const std::filesystem::path p =
      std::filesystem::path(CLIFFHOP_SOURCE_DIR) / "examples" / "paper-mars-4.yaml";
  EXPECT_EQ(dump(loadScenario(p)), dump(defaultScenario()));
}

}  // namespace
}  // namespace cliffhop::planner
