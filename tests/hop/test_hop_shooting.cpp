#include "cliffhop/hop/hop_shooting.hpp"

#include <gtest/gtest.h>

#include "hop_test_support.hpp"

#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"

namespace cliffhop::hop {
namespace {

using test::marsHop;

TEST(HopShooting, StraightUpIsTheBurnCoastClosedForm) {
  const HopRequest req = marsHop({0, 0.15, 1.27});
  const HopSolution s = optimizeHopShooting(req);
  ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason;
  const auto ref =
      burnCoastForRise(3.0, req.robot.thruster.thrust_max, req.robot.thruster.isp, 3.71, 1.27);
  EXPECT_NEAR(s.propellant / ref->propellant, 1.0, 1e-4);
  EXPECT_NEAR(s.flight_time / ref->flight_time, 1.0, 1e-3);
}

TEST(HopShooting, AgreesWithTheIpoptCollocation) {
  // Two methods, one problem: the propellant agrees to a fraction of a per cent (the shooting
  // steers linearly in angle, the collocation freely, so the collocation may be a hair lower).
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(0.5, 0.15, 1.27), Eigen::Vector3d(1.0, 0.15, 1.0),
        Eigen::Vector3d(-0.8, 0.15, 2.5)}) {
    const HopRequest req = marsHop(target);
    const HopSolution a = optimizeHop(req);
    const HopSolution b = optimizeHopShooting(req);
    ASSERT_EQ(a.status, HopStatus::kOptimal) << a.reason;
    ASSERT_EQ(b.status, HopStatus::kOptimal) << b.reason;
    EXPECT_NEAR(b.propellant / a.propellant, 1.0, 0.005) << target.transpose();
    EXPECT_GE(b.propellant, b.impulsive_bound);
  }
}

TEST(HopShooting, InfeasibleThrustIsReported) {
  HopRequest req = marsHop({0, 0.15, 1.0});
  req.robot.thruster.thrust_max = 5.0;  // below the 11.1 N weight
  const HopSolution s = optimizeHopShooting(req);
  EXPECT_EQ(s.status, HopStatus::kInfeasible);
}

TEST(HopShooting, LevelAndDownwardHopsNeedTheBrakeAndAgreeWithIpoptsBrakingMesh) {
  // Level, sideways and downward hops land too fast on any coast through the target; with a
  // final braking burn they land at the touchdown limit. Ipopt's braking mesh (3 intervals)
  // and the shooting's constant-direction brake are different parameterisations of the same
  // manoeuvre: they agree to within 8 % (measured 4-6 %), and neither beats the impulsive bound.
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(1.0, 0.15, 0.0), Eigen::Vector3d(1.0, 0.15, -0.25),
        Eigen::Vector3d(0.5, 0.15, -0.5)}) {
    HopRequest req = marsHop(target);
    ShootingOptions coast;
    coast.brake = Brake::kNever;
    EXPECT_NE(optimizeHopShooting(req, coast).status, HopStatus::kOptimal) << target.transpose();
    const HopSolution b = optimizeHopShooting(req);  // Brake::kWhenNeeded
    ASSERT_EQ(b.status, HopStatus::kOptimal) << b.reason << " " << target.transpose();
    EXPECT_LE(b.touchdown_speed, req.limits.touchdown_speed_max + 1e-6);
    EXPECT_GE(b.propellant, b.impulsive_bound);
    EXPECT_NEAR((b.nodes.back().p_W - req.target_W).norm(), 0.0, 1e-6);
    const HopSolution a = optimizeHop(req);
    ASSERT_EQ(a.status, HopStatus::kOptimal) << a.reason;
    EXPECT_NEAR(b.propellant / a.propellant, 1.0, 0.08) << target.transpose();
    // The brake burns at the end: thrust in the last node, none in mid-coast.
    EXPECT_GT(b.nodes.back().thrust_W.norm(), 0.0);
  }
}

TEST(HopShooting, AHopThatCoastsNeedsNoBrake) {
  // kWhenNeeded is the coast-only answer wherever that exists.
  const HopRequest req = marsHop({0.5, 0.15, 1.27});
  ShootingOptions coast;
  coast.brake = Brake::kNever;
  const HopSolution a = optimizeHopShooting(req, coast);
  const HopSolution b = optimizeHopShooting(req);
  ASSERT_EQ(a.status, HopStatus::kOptimal) << a.reason;
  EXPECT_DOUBLE_EQ(a.propellant, b.propellant);
  EXPECT_DOUBLE_EQ(b.nodes.back().thrust_W.norm(), 0.0);
}

}  // namespace
}  // namespace cliffhop::hop
