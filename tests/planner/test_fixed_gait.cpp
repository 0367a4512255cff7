#include "cliffhop/planner/fixed_gait.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"
#include "gait_scenario.hpp"

namespace cliffhop::planner {
namespace {

using ::testing::HasSubstr;

using test::gaitScenario;

FlatWallSites wall(double height, double shear = 40.0) {
  return FlatWallSites(-0.5, 2.0, -0.2, height, 0.01,
                       formation::GripCapacity::isotropic(shear, 0.1));
}

TEST(FixedGait, ThePapersGaitUpAFlatWall) {
  const Scenario s = gaitScenario();
  const FlatWallSites sites = wall(10.0);
  const PlanResult r = planFixedGait(s, sites, 5.0);
  ASSERT_TRUE(r.solved()) << r.reason;
  // Each round of 4 hops lifts the formation 1.27 m: 4 rounds to pass 5 m.
  EXPECT_EQ(r.plan.hops.size(), 16u);
  EXPECT_NEAR(r.plan.totals.height_climbed, 4 * 1.27, 1e-9);
  // One hop at a time, 1.5 s each.
  EXPECT_NEAR(r.plan.totals.time, 16 * 1.5, 16 * 0.01);
  // The first hop is the paper's 5 g; later ones are lighter.
  const auto ref = hop::burnCoastForRise(3.0, 15.99, 340.2, 3.71, 1.27);
  EXPECT_NEAR(r.plan.hops.front().propellant / ref->propellant, 1.0, 0.001);
  EXPECT_LT(r.plan.hops.back().propellant, r.plan.hops.front().propellant);
  for (std::size_t k = 1; k < r.plan.hops.size(); ++k) {
    EXPECT_GE(r.plan.hops[k].start_time,
              r.plan.hops[k - 1].start_time + r.plan.hops[k - 1].duration - 1e-12);
  }
  EXPECT_GE(r.plan.totals.worst_contingency_margin, 1.0);
  EXPECT_EQ(r.plan.totals.propellant_used.size(), 4u);
  EXPECT_NEAR(r.plan.totals.propellant_used[0] + r.plan.totals.propellant_left[0], 1.0, 1e-12);
}

TEST(FixedGait, TwoAtOnceTakesHalfTheTime) {
  FixedGaitOptions o;
  o.hop_at_once = 2;
  const FlatWallSites sites = wall(10.0);
  const PlanResult one = planFixedGait(gaitScenario(), sites, 2.0);
  const PlanResult two = planFixedGait(gaitScenario(), sites, 2.0, o);
  ASSERT_TRUE(one.solved() && two.solved()) << one.reason << two.reason;
  EXPECT_NEAR(two.plan.totals.time, one.plan.totals.time / 2.0, 0.05);
}

TEST(FixedGait, SaysWhereItGotStuckAndWhy) {
  const FlatWallSites sites = wall(3.0);  // the wall's sites end at 3 m
  const PlanResult r = planFixedGait(gaitScenario(), sites, 5.0);
  EXPECT_FALSE(r.solved());
  EXPECT_THAT(r.reason, HasSubstr("finds no usable grip site"));
  EXPECT_THAT(r.reason, HasSubstr("stuck at height"));
  EXPECT_FALSE(r.plan.hops.empty());

  // 14 N holds a robot's own 11.1 N, not a share of a hanging one's as well.
  const FlatWallSites weak = wall(10.0, 14.0);
  const PlanResult w = planFixedGait(gaitScenario(), weak, 5.0);
  EXPECT_FALSE(w.solved());
  EXPECT_THAT(w.reason, HasSubstr("contingency"));
}

}  // namespace
}  // namespace cliffhop::planner
