#include "cliffhop/dynamics/hop_optimizer.hpp"

#include <gtest/gtest.h>

#include "cliffhop/dynamics/burn_coast.hpp"

namespace cliffhop::dynamics {
namespace {

HopRequest straightUp(double rise, double g = 3.71) {
  HopRequest r;
  r.gravity = GravityField::uniform(g);
  r.start_W = Eigen::Vector3d(0, r.robot.radius(), 0);
  r.target_W = Eigen::Vector3d(0, r.robot.radius(), rise);
  return r;
}

TEST(HopOptimizer, StraightUpIsTheBurnCoastClosedForm) {
  // Flat vertical wall, uniform gravity, no approach constraint, no clearance margin: the
  // least-propellant hop is a full-thrust burn and a coast to the apex.
  for (double rise : {0.5, 1.27, 3.0}) {
    const HopRequest req = straightUp(rise);
    const HopSolution s = optimizeHop(req);
    ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason;
    const auto ref = burnCoastForRise(req.robot.mass, req.robot.thruster.thrust_max,
                                      req.robot.thruster.isp, 3.71, rise);
    ASSERT_TRUE(ref);
    EXPECT_NEAR(s.propellant / ref->propellant, 1.0, 0.005) << rise;
    EXPECT_NEAR(s.burn_time / ref->burn_time, 1.0, 0.01) << rise;
    EXPECT_NEAR(s.flight_time / ref->flight_time, 1.0, 0.01) << rise;
    EXPECT_GT(s.propellant, s.impulsive_bound) << rise;
    // Arrives at the apex: the cost is quadratic in a late arrival, so a few cm/s is converged.
    EXPECT_LT(s.touchdown_speed, 0.02) << rise;
  }
}

TEST(HopOptimizer, NeverBelowTheImpulsiveBound) {
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(1.0, 0.15, 1.0), Eigen::Vector3d(-0.5, 0.15, 2.0),
        Eigen::Vector3d(0.3, 0.15, 0.2)}) {
    HopRequest req = straightUp(0.0);
    req.target_W = target;
    const HopSolution s = optimizeHop(req);
    ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason << " " << target.transpose();
    EXPECT_GE(s.propellant, s.impulsive_bound);
    EXPECT_LE(s.touchdown_speed, req.limits.touchdown_speed_max + 1e-6);
    EXPECT_LE(s.nodes.back().v_W.z(), 1e-9);
    EXPECT_NEAR((s.nodes.back().p_W - target).norm(), 0.0, 1e-6);
    // Node times never step back, not even by rounding at a phase switch (plan files reject it).
    for (std::size_t k = 1; k < s.nodes.size(); ++k) EXPECT_GE(s.nodes[k].t, s.nodes[k - 1].t) << k;
  }
}

TEST(HopOptimizer, ThrustToWeightOfOneIsInfeasibleAndSaysSo) {
  HopRequest req = straightUp(1.0);
  req.robot.thruster.thrust_max = req.robot.mass * 3.71;
  const HopSolution s = optimizeHop(req);
  EXPECT_EQ(s.status, HopStatus::kInfeasible);
  EXPECT_NE(s.reason.find("thrust-to-weight"), std::string::npos) << s.reason;
}

TEST(HopOptimizer, TooLittlePropellantIsInfeasible) {
  HopRequest req = straightUp(50.0);
  req.robot.propellant = 0.01;
  const HopSolution s = optimizeHop(req);
  EXPECT_EQ(s.status, HopStatus::kInfeasible);
  EXPECT_NE(s.reason.find("impulsive bound"), std::string::npos) << s.reason;
}

}  // namespace
}  // namespace cliffhop::dynamics
