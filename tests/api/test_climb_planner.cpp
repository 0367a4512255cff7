#include "cliffhop/api/climb_planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"
#include "cliffhop/planner/scenario_io.hpp"
#include "gait_scenario.hpp"

namespace cliffhop {
namespace {

using ::testing::HasSubstr;

using test::gaitScenario;

std::string keyOf(ClimbPlanner& p, const PlanRequest& r) {
  try {
    (void)p.plan(r);
  } catch (const InputError& e) {
    return e.key();
  }
  return "";
}

TEST(ApiClimbPlanner, AutoIsTheStanceSearchOnTheFlatWallToo) {
  // The search climbs the paper's wall in fewer hops and less propellant than its gait.
  ClimbPlanner planner(gaitScenario(), Terrain());
  PlanRequest request;
  request.goal_height_m = 5.0;
  const PlanResult searched = planner.plan(request);
  ASSERT_EQ(searched.status, PlanStatus::solved) << searched.reason;
  EXPECT_EQ(searched.plan.planner, "stance-search");
  request.planner = PlannerKind::fixed_gait;
  const PlanResult gait = planner.plan(request);
  ASSERT_EQ(gait.status, PlanStatus::solved) << gait.reason;
  double p_search = 0.0, p_gait = 0.0;
  for (double p : searched.plan.totals.propellant_used) p_search += p;
  for (double p : gait.plan.totals.propellant_used) p_gait += p;
  EXPECT_LT(p_search, p_gait);
  EXPECT_LT(searched.plan.hops.size(), gait.plan.hops.size());
}

TEST(ApiClimbPlanner, TheFixedGaitIsThePapersGait) {
  ClimbPlanner planner(gaitScenario(), Terrain());
  PlanRequest request;
  request.planner = PlannerKind::fixed_gait;
  request.goal_height_m = 2.5;
  const PlanResult r = planner.plan(request);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  EXPECT_EQ(r.plan.planner, "fixed-gait");
  // Two rounds of four 1.27 m hops pass 2.5 m.
  EXPECT_EQ(r.plan.hops.size(), 8u);
  EXPECT_NEAR(r.plan.totals.height_climbed, 2 * 1.27, 1e-9);
  // The plan records the terrain's grip and the request as planned.
  ASSERT_TRUE(r.plan.wall_spines.has_value());
  EXPECT_EQ(*r.plan.wall_spines, 30.0);
  EXPECT_EQ(r.plan.scenario.plan.planner, PlannerKind::fixed_gait);
  EXPECT_EQ(r.plan.scenario.plan.goal_height_m, 2.5);
}

TEST(ApiClimbPlanner, ThePlanFileRecordsTheRequest) {
  ClimbPlanner planner(gaitScenario(), Terrain());
  PlanRequest request;
  request.planner = PlannerKind::fixed_gait;
  request.goal_height_m = 1.2;
  request.hop_rise_m = 0.9;
  const PlanResult r = planner.plan(request);
  ASSERT_TRUE(r.solved()) << r.reason;
  const planner::Plan back = planner::planFromJson(planner::toJson(r.plan), "<memory>");
  EXPECT_EQ(back.scenario.plan.hop_rise_m, 0.9);
  EXPECT_EQ(back.scenario.plan.goal_height_m, 1.2);
  EXPECT_EQ(back.scenario.plan.planner, PlannerKind::fixed_gait);
}

TEST(ApiClimbPlanner, AWallTooShortHasNoRouteAndSaysWhere) {
  ClimbPlanner planner(planner::defaultScenario(), Terrain::flatWall(30.0, 2.0));
  PlanRequest request;
  request.planner = PlannerKind::stance_search;
  request.goal_height_m = 3.0;
  const PlanResult r = planner.plan(request);
  EXPECT_EQ(r.status, PlanStatus::no_route);
  EXPECT_FALSE(r.solved());
  // The sites end 2 m above the start: the goal 3 m up is out of reach, said without a search.
  EXPECT_THAT(r.reason, HasSubstr("is above the highest usable grip site"));
  ASSERT_TRUE(r.no_route.has_value());
  ASSERT_TRUE(r.no_route->blocked_z_m.has_value());
  EXPECT_NEAR((*r.no_route->blocked_z_m)[0], 2.0, 1e-9);
  EXPECT_NEAR((*r.no_route->blocked_z_m)[1], 3.0, 1e-9);
  EXPECT_NEAR(r.no_route->highest_m, 2.0, 1e-9);
}

TEST(ApiClimbPlanner, NoSiteNearAStartIsAnInvalidStart) {
  // The flat wall's sites are 5 cm apart for the search: none lies within 1 mm of every start.
  ClimbPlanner planner(planner::defaultScenario(), Terrain());
  PlanRequest request;
  request.planner = PlannerKind::stance_search;
  request.goal_height_m = 1.0;
  request.site_radius_m = 1e-4;
  Scenario s = planner::defaultScenario();
  s.formation.positions[0].x() += 0.021;  // between two sites of the 5 cm grid
  ClimbPlanner off(s, Terrain());
  const PlanResult r = off.plan(request);
  EXPECT_EQ(r.status, PlanStatus::invalid_start);
  EXPECT_THAT(r.reason, HasSubstr("robot 1 has no usable grip site"));
}

TEST(ApiClimbPlanner, ABadRequestNamesItsField) {
  ClimbPlanner planner(planner::defaultScenario(), Terrain());
  PlanRequest r;
  r.goal_height_m = -1.0;
  EXPECT_EQ(keyOf(planner, r), "plan.goal_height_m");
  r = {};
  r.hop_at_once = 4;  // of 4 robots
  EXPECT_EQ(keyOf(planner, r), "plan.hop_at_once");
  r = {};
  r.heuristic_weight = 0.5;
  EXPECT_EQ(keyOf(planner, r), "plan.heuristic_weight");
  r = {};
  r.objective = PlanObjective::weighted;
  r.weight_propellant_per_kg = 0.0;
  EXPECT_EQ(keyOf(planner, r), "plan.weight_propellant_per_kg");
  r = {};
  r.time_limit_s = std::nan("");
  EXPECT_EQ(keyOf(planner, r), "plan.time_limit_s");
}

TEST(ApiClimbPlanner, AScenarioBuiltInCodeIsCheckedAsAFileIs) {
  Scenario s;
  s.robot.thruster.isp = -340.0;
  try {
    ClimbPlanner planner(s, Terrain());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "robot.thruster.isp_s");
  }
}

TEST(ApiClimbPlanner, TheScenarioFilesPlanSectionIsTheRequest) {
  const Scenario s = planner::parseScenario(
      "tethers: {rest_length_m: 1.5, stiffness_n_m: 30, max_length_m: 3}\n"
      "plan: {goal_height_m: 1.2, planner: fixed-gait, hop_rise_m: 0.6}\n",
      "run.yaml");
  EXPECT_EQ(s.plan.goal_height_m, 1.2);
  EXPECT_EQ(s.plan.hop_rise_m, 0.6);
  ClimbPlanner planner(s, Terrain());
  const PlanResult r = planner.plan();
  ASSERT_TRUE(r.solved()) << r.reason;
  EXPECT_NEAR(r.plan.totals.height_climbed, 2 * 0.6, 1e-9);
}

TEST(ApiClimbPlanner, APlanSectionsBadValueNamesFileLineAndKey) {
  try {
    (void)planner::parseScenario("plan:\n  goal_height_m: -3\n", "run.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "plan.goal_height_m");
    EXPECT_EQ(e.file(), "run.yaml");
    EXPECT_EQ(e.line(), 2);
  }
  try {
    (void)planner::parseScenario("plan: {planner: prm}\n", "run.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "plan.planner");
  }
}

}  // namespace
}  // namespace cliffhop
