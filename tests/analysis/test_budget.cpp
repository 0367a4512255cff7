#include "cliffhop/analysis/budget.hpp"

#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"
#include "cliffhop/hop/burn_coast.hpp"

namespace cliffhop::analysis {
namespace {

TEST(Budget, ThePapersGaitGivesThePapersNumbers) {
  // Sec. V: 4 robots, 1 kg of propellant each, Mars, 1.27 m hops of 5 g, one at a time:
  // 200 hops per robot, 254 m in 1200 s.
  const ClimbBudget b = fixedGaitBudget(planner::defaultScenario(), 1.0, GaitOptions{});
  ASSERT_TRUE(b.feasible);
  EXPECT_EQ(b.hops_per_robot, 200);
  EXPECT_NEAR(b.climb, 254.0, 1e-9);
  EXPECT_NEAR(b.time, 1200.0, 1.0);
  EXPECT_NEAR(b.first_hop_propellant, 0.005, 2e-5);
  EXPECT_DOUBLE_EQ(b.first_hop_propellant, b.last_hop_propellant);
}

TEST(Budget, MassAwareAccountingClimbsFarther) {
  GaitOptions g;
  g.accounting = PropellantAccounting::kMassAware;
  const ClimbBudget paper = fixedGaitBudget(planner::defaultScenario(), 1.0, GaitOptions{});
  const ClimbBudget aware = fixedGaitBudget(planner::defaultScenario(), 1.0, g);
  EXPECT_GT(aware.climb, paper.climb * 1.1);
  EXPECT_LT(aware.last_hop_propellant, aware.first_hop_propellant);
  // The last hop is made at (nearly) the dry mass: check it against the closed form there.
  const auto last =
      hop::burnCoastForRise(aware.final_mass + aware.last_hop_propellant, 15.99, 340.2, 3.71, 1.27);
  EXPECT_NEAR(aware.last_hop_propellant, last->propellant, 1e-12);
  EXPECT_NEAR(aware.final_mass, 2.0 + aware.propellant_left, 1e-9);
  EXPECT_LT(aware.propellant_left, aware.last_hop_propellant);
}

TEST(Budget, HoppingTwoAtOnceHalvesTheTime) {
  GaitOptions two;
  two.hop_at_once = 2;
  const ClimbBudget one = fixedGaitBudget(planner::defaultScenario(), 1.0, GaitOptions{});
  const ClimbBudget b = fixedGaitBudget(planner::defaultScenario(), 1.0, two);
  EXPECT_DOUBLE_EQ(b.climb, one.climb);
  EXPECT_NEAR(b.time, one.time / 2.0, 1e-9);
}

TEST(Budget, LongerHopsCostLessPerMetre) {
  GaitOptions longer;
  longer.hop_rise = 3.0;
  EXPECT_GT(fixedGaitBudget(planner::defaultScenario(), 1.0, longer).climb,
            fixedGaitBudget(planner::defaultScenario(), 1.0, GaitOptions{}).climb);
}

TEST(Budget, ABadGaitIsAnInputErrorAndAWeakEngineInfeasible) {
  GaitOptions g;
  g.hop_at_once = 4;  // nobody left anchored
  EXPECT_THROW((void)fixedGaitBudget(planner::defaultScenario(), 1.0, g), InputError);
  g = GaitOptions{};
  g.hop_rise = -1.0;
  EXPECT_THROW((void)fixedGaitBudget(planner::defaultScenario(), 1.0, g), InputError);
  g = GaitOptions{};
  g.throttle = 0.5;  // 8 N against 11.1 N of weight
  const ClimbBudget b = fixedGaitBudget(planner::defaultScenario(), 1.0, g);
  EXPECT_FALSE(b.feasible);
  EXPECT_NE(b.reason.find("thrust-to-weight"), std::string::npos);
}

}  // namespace
}  // namespace cliffhop::analysis
