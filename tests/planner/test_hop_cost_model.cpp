#include "cliffhop/planner/hop_cost_model.hpp"

#include <gtest/gtest.h>

#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"

namespace cliffhop::planner {
namespace {

HopCostModel marsModel() {
  HopTableGrid grid;
  grid.rise_min = 1.0;
  grid.rise_max = 3.0;
  grid.rise_step = 0.5;
  grid.across_max = 1.0;
  grid.across_step = 0.5;
  grid.mass_levels = 4;
  return HopCostModel(dynamics::RobotParams{}, dynamics::GravityField::uniform(3.71),
                      hop::HopLimits{}, grid);
}

TEST(HopCostModel, GridPointsAreTheOptimisedHops) {
  const HopCostModel m = marsModel();
  EXPECT_EQ(m.feasibleEntries(), m.entries());
  // Straight up at full mass: the closed form.
  const auto c = m.cost(1.5, 0.0, 3.0);
  ASSERT_TRUE(c);
  const auto ref = hop::burnCoastForRise(3.0, 15.99, 340.2, 3.71, 1.5);
  EXPECT_NEAR(c->propellant / ref->propellant, 1.0, 1e-4);
  EXPECT_NEAR(c->flight_time / ref->flight_time, 1.0, 1e-3);
}

TEST(HopCostModel, InterpolationIsCloseToTheOptimum) {
  const HopCostModel m = marsModel();
  hop::HopRequest req;
  req.start_W = Eigen::Vector3d(0, 0.15, 0);
  req.target_W = Eigen::Vector3d(0.3, 0.15, 1.27);
  req.mass = 2.6;
  const auto exact = hop::optimizeHop(req);
  ASSERT_EQ(exact.status, hop::HopStatus::kOptimal);
  const auto c = m.cost(1.27, 0.3, 2.6);
  ASSERT_TRUE(c);
  // Bilinear in a cell of 0.5 m and linear across four mass levels: within a few per cent
  // (the search only ranks hops with it; the plan's hops are solved exactly).
  EXPECT_NEAR(c->propellant / exact.propellant, 1.0, 0.03);
}

TEST(HopCostModel, OutsideTheTableIsNoHop) {
  const HopCostModel m = marsModel();
  EXPECT_FALSE(m.cost(3.1, 0.0, 3.0));
  EXPECT_FALSE(m.cost(1.0, 1.5, 3.0));
  EXPECT_FALSE(m.cost(0.9, 0.0, 3.0));
}

TEST(HopCostModel, HeuristicNeverExceedsACost) {
  const HopCostModel m = marsModel();
  const double h = m.leastPropellantPerMetre(3.0);
  for (double rise : {1.0, 1.27, 2.0, 3.0}) {
    for (double across : {0.0, 0.4, 1.0}) {
      for (double mass : {2.1, 2.5, 3.0}) {
        const auto c = m.cost(rise, across, mass);
        ASSERT_TRUE(c);
        EXPECT_LE(h * rise, c->propellant * (1 + 1e-9)) << rise << " " << across << " " << mass;
      }
    }
  }
  EXPECT_GT(m.leastTimePerMetre(), 0.0);
}

}  // namespace
}  // namespace cliffhop::planner
