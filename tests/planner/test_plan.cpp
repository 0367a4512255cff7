#include "cliffhop/planner/plan.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::planner {
namespace {

using ::testing::HasSubstr;

Plan twoHopPlan() {
  Plan p;
  p.scenario = defaultScenario();
  p.planner = "fixed-gait";
  p.objective = "propellant";
  p.goal_height = 1.27;
  p.start_W = p.scenario.formation.positions;
  p.start_sites = {10, 11, 12, 13};
  for (int r : {1, 2}) {
    PlannedHop h;
    h.robot = r;
    h.from_site = 9 + r;
    h.to_site = 19 + r;
    h.from_W = p.start_W[static_cast<std::size_t>(r - 1)];
    h.to_W = h.from_W + Eigen::Vector3d(0, 0, 1.27);
    h.start_time = 1.5 * (r - 1);
    h.duration = 1.5;
    h.propellant = 0.005;
    h.mass_before = 3.0;
    h.contingency_margin = 1.8 + 0.1 * r;
    h.thrust = {{0.0, {0, 0, 15.99}}, {1.04, {0, 0, 15.99}}, {1.04, {0, 0, 0}}, {1.5, {0, 0, 0}}};
    p.hops.push_back(h);
  }
  p.computeTotals();
  return p;
}

TEST(Plan, TotalsFollowFromTheHops) {
  const Plan p = twoHopPlan();
  EXPECT_DOUBLE_EQ(p.totals.time, 3.0);
  EXPECT_DOUBLE_EQ(p.totals.propellant_used[0], 0.005);
  EXPECT_DOUBLE_EQ(p.totals.propellant_used[2], 0.0);
  EXPECT_DOUBLE_EQ(p.totals.propellant_left[1], 0.995);
  EXPECT_DOUBLE_EQ(p.totals.worst_contingency_margin, 1.9);
  // Robots 3 and 4 have not moved: the formation's lowest robot is still at 0.
  EXPECT_DOUBLE_EQ(p.totals.height_climbed, 0.0);
}

TEST(Plan, JsonRoundTrip) {
  const Plan p = twoHopPlan();
  const auto j = toJson(p);
  EXPECT_EQ(j["cliffhop_plan"], 1);
  EXPECT_EQ(j["hops"].size(), 2u);
  const Plan q = planFromJson(nlohmann::json::parse(j.dump()), "plan.json");
  EXPECT_EQ(toJson(q).dump(), j.dump());
}

TEST(Plan, JsonRoundTripOfTheWallGrip) {
  Plan p = twoHopPlan();
  EXPECT_FALSE(planFromJson(nlohmann::json::parse(toJson(p).dump()), "plan.json").wall_spines);
  p.wall_spines = 30.0;
  const auto j = toJson(p);
  EXPECT_EQ(j["wall_spines"], 30.0);
  const Plan q = planFromJson(nlohmann::json::parse(j.dump()), "plan.json");
  ASSERT_TRUE(q.wall_spines);
  EXPECT_EQ(*q.wall_spines, 30.0);
  EXPECT_EQ(toJson(q).dump(), j.dump());
  auto bad = nlohmann::json::parse(j.dump());
  bad["wall_spines"] = -1;
  EXPECT_THROW((void)planFromJson(bad, "plan.json"), InputError);
}

TEST(Plan, JsonRoundTripOfHowAHopFlies) {
  Plan p = twoHopPlan();
  p.hops[0].flown_miss = 0.012;
  p.hops[0].flown_pointing_error_deg = 0.8;
  const auto j = toJson(p);
  EXPECT_EQ(j["hops"][0]["flown_miss_m"], 0.012);
  EXPECT_FALSE(j["hops"][1].contains("flown_miss_m"));
  const Plan q = planFromJson(nlohmann::json::parse(j.dump()), "plan.json");
  ASSERT_TRUE(q.hops[0].flown_miss && q.hops[0].flown_pointing_error_deg);
  EXPECT_EQ(*q.hops[0].flown_miss, 0.012);
  EXPECT_FALSE(q.hops[1].flown_miss);
  EXPECT_EQ(toJson(q).dump(), j.dump());
  auto bad = nlohmann::json::parse(j.dump());
  bad["hops"][0]["flown_miss_m"] = -0.1;
  try {
    (void)planFromJson(bad, "plan.json");
    ADD_FAILURE() << "a negative miss was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hops[0].flown_miss_m"));
  }
}

TEST(Plan, BadFieldsAreNamed) {
  auto j = nlohmann::json::parse(toJson(twoHopPlan()).dump());
  auto expectError = [](const nlohmann::json& bad, const std::string& key,
                        const std::string& text) {
    try {
      (void)planFromJson(bad, "p.json");
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_THAT(e.what(), HasSubstr(text));
      EXPECT_THAT(e.what(), HasSubstr("p.json"));
    }
  };
  auto bad = j;
  bad["hops"][1]["robot"] = 7;
  expectError(bad, "hops[1].robot", "must be 1..4");
  bad = j;
  bad["hops"][0].erase("duration_s");
  expectError(bad, "hops[0].duration_s", "is missing");
  bad = j;
  bad["hops"][0]["thrust_profile"][2]["t_s"] = 0.5;
  expectError(bad, "hops[0].thrust_profile[2].t_s", "must not go back in time");
  bad = j;
  bad["scenario"]["robot"]["mass_kg"] = -1;
  expectError(bad, "scenario.robot.mass_kg", "must be > 0");
  bad = j;
  bad["cliffhop_plan"] = 9;
  expectError(bad, "cliffhop_plan", "must be 1");
  bad = j;
  bad["start"].erase(0);
  expectError(bad, "start", "lists 3 robots");
}

TEST(Plan, MissingAndBrokenFiles) {
  EXPECT_THROW((void)loadPlan("/no/such/plan.json"), InputError);
}

}  // namespace
}  // namespace cliffhop::planner
