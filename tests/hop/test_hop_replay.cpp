#include "cliffhop/hop/hop_replay.hpp"

#include <gtest/gtest.h>

#include "hop_test_support.hpp"

#include "cliffhop/hop/hop_optimizer.hpp"

namespace cliffhop::hop {
namespace {

using test::marsHop;

TEST(HopReplay, StraightUpLandsOnTheTargetWithThePlannedPropellant) {
  const HopRequest req = marsHop({0, 0.15, 1.27});
  const HopSolution sol = optimizeHop(req);
  ASSERT_EQ(sol.status, HopStatus::kOptimal);
  const HopReplay rep = replayHop(sol, req);
  ASSERT_TRUE(rep.ok) << rep.message;
  // Thrust along a fixed axis needs no slew: the replay is the optimiser's model exactly, up to
  // the trapezoidal discretisation of the burn.
  EXPECT_LT(rep.landing_error, 0.005);
  EXPECT_NEAR(rep.propellant / sol.propellant, 1.0, 1e-3);
  EXPECT_LT(rep.max_pointing_error_deg, 1.0);
  ASSERT_FALSE(rep.samples.empty());
  EXPECT_NEAR(rep.samples.front().state.mass, req.robot.mass, 1e-12);
}

TEST(HopReplay, ATurningProfileIsTrackedByTheWheels) {
  const HopRequest req = marsHop({1.0, 0.15, 1.0});
  const HopSolution sol = optimizeHop(req);
  ASSERT_EQ(sol.status, HopStatus::kOptimal) << sol.reason;
  const HopReplay rep = replayHop(sol, req);
  ASSERT_TRUE(rep.ok) << rep.message;
  // The attitude loop lags the commanded direction a little: the landing error stays small
  // against the 0.3 m robot, and the propellant is the plan's (the engine runs as commanded).
  EXPECT_LT(rep.landing_error, 0.1);
  EXPECT_NEAR(rep.propellant / sol.propellant, 1.0, 1e-3);
}

TEST(HopReplay, WeakWheelsMissTheTarget) {
  // The same hop with wheels 100 times weaker cannot turn the thrust as planned: the replay
  // must show it (this is what the simulation is for).
  HopRequest req = marsHop({1.0, 0.15, 1.0});
  const HopSolution sol = optimizeHop(req);
  ASSERT_EQ(sol.status, HopStatus::kOptimal);
  HopRequest weak = req;
  weak.robot.wheels.torque_max /= 100.0;
  const HopReplay good = replayHop(sol, req);
  const HopReplay bad = replayHop(sol, weak);
  ASSERT_TRUE(bad.ok);
  EXPECT_GT(bad.landing_error, 2.0 * good.landing_error + 0.01);
}

}  // namespace
}  // namespace cliffhop::hop
