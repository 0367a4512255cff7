#include "cliffhop/api/simulate.hpp"

#include <gtest/gtest.h>

#include "cliffhop/api/climb_planner.hpp"
#include "cliffhop/core/error.hpp"
#include "gait_scenario.hpp"

namespace cliffhop {
namespace {

using test::gaitScenario;

const Plan& shortPlan() {
  static const Plan plan = [] {
    ClimbPlanner planner(gaitScenario(), Terrain());
    PlanRequest request;
    request.goal_height_m = 1.2;
    PlanResult r = planner.plan(request);
    EXPECT_TRUE(r.solved()) << r.reason;
    return r.plan;
  }();
  return plan;
}

TEST(ApiSimulate, ThePlanFliesOnItsTerrain) {
  const SimulationResult sim = simulate(gaitScenario(), Terrain(), shortPlan());
  EXPECT_TRUE(sim.succeeded) << sim.message;
  EXPECT_EQ(sim.hops_simulated, shortPlan().hops.size());
  EXPECT_NEAR(sim.height, shortPlan().totals.height_climbed, 0.01);
  // The flat wall's grip: 30 spines of 1.5 N.
  EXPECT_NEAR(sim.grip_capacity, 30.0 * 1.5, 1e-9);
}

TEST(ApiSimulate, OtherRobotsFlyThePlan) {
  // A weaker grip than the plan's wall gives: the same hops, held by less.
  Scenario weak = gaitScenario();
  weak.microspines.capacity_mean = 1.0;
  const SimulationResult sim = simulate(weak, Terrain(), shortPlan());
  EXPECT_NEAR(sim.grip_capacity, 30.0 * 1.0, 1e-9);
}

TEST(ApiSimulate, AFormationOfOtherSizeIsAnError) {
  Scenario six = gaitScenario();
  six.formation.robots = 6;
  six.formation.positions.clear();
  six.resolve();
  try {
    (void)simulate(six, Terrain(), shortPlan());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "scenario.formation.robots");
  }
}

TEST(ApiSimulate, APlanIsFlownOnlyOnTheTerrainItWasMadeOn) {
  TerrainSpec spec;
  spec.width_m = 4.0;
  spec.height_m = 6.0;
  const Terrain cliff = Terrain::generate(spec);
  try {
    (void)simulate(gaitScenario(), cliff, shortPlan());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "plan");
  }
  // A terrain's plan whose sites the terrain does not have.
  Plan other = shortPlan();
  other.wall_spines.reset();
  other.terrain_file = "elsewhere.bt";
  other.start_sites.assign(other.start_sites.size(), 1L << 40);
  try {
    (void)simulate(gaitScenario(), cliff, other);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "plan.start_sites[0]");
  }
  // A terrain's plan on the flat wall.
  try {
    (void)simulate(gaitScenario(), Terrain(), other);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "plan");
  }
}

}  // namespace
}  // namespace cliffhop
