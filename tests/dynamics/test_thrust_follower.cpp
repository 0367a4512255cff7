#include "cliffhop/dynamics/thrust_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cliffhop::dynamics {
namespace {

// A burn up and across, a coast, a braking burn straight down.
ThrustFollower burnCoastBrake() {
  return ThrustFollower({{0.0, {0, 0, 16}},
                         {1.0, {16, 0, 0}},
                         {1.0, {0, 0, 0}},
                         {2.0, {0, 0, 0}},
                         {2.0, {0, 0, -10}},
                         {2.5, {0, 0, -10}}});
}

TEST(ThrustFollower, IntervalsAndLinearThrust) {
  const ThrustFollower f = burnCoastBrake();
  EXPECT_EQ(f.intervals(), 5u);
  EXPECT_DOUBLE_EQ(f.duration(), 2.5);
  EXPECT_EQ(f.interval(-1.0), 0u);
  EXPECT_EQ(f.interval(0.5), 0u);
  EXPECT_EQ(f.interval(1.5), 2u);
  EXPECT_EQ(f.interval(2.2), 4u);
  EXPECT_EQ(f.interval(9.0), 4u);
  EXPECT_TRUE(f.thrust(0, 0.5).isApprox(Eigen::Vector3d(8, 0, 8)));
  EXPECT_TRUE(f.initialAxis().isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(ThrustFollower, CommandsMagnitudeDirectionAndRate) {
  const ThrustFollower f = burnCoastBrake();
  const RobotState s;
  const RobotCommand c = f.command(0, 0.5, s);
  EXPECT_NEAR(c.thrust, std::sqrt(128.0), 1e-12);
  EXPECT_TRUE(c.axis_W.isApprox(Eigen::Vector3d(1, 0, 1).normalized()));
  // The direction turns from +z to +x about +y: a positive feed-forward rate about y.
  EXPECT_GT(c.rate_B.y(), 0.0);
}

TEST(ThrustFollower, CoastsTurnToTheNextBurn) {
  const ThrustFollower f = burnCoastBrake();
  const RobotState s;
  // The coast before the braking burn turns the axis from the burn's last direction (+x) to
  // the brake's (-z), from rest to rest: a smoothstep of the angle over the coast, [1, 2] s.
  EXPECT_TRUE(f.command(2, 1.0, s).axis_W.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(f.command(2, 1.0, s).rate_B.norm(), 0.0, 1e-12);
  const RobotCommand c = f.command(2, 1.5, s);
  EXPECT_DOUBLE_EQ(c.thrust, 0.0);
  EXPECT_TRUE(c.axis_W.isApprox(Eigen::Vector3d(1, 0, -1).normalized()));
  // Halfway the rate peaks: angle 1.5 / T = (pi / 2) 1.5 / 1 s, about +y (x turning to -z).
  EXPECT_TRUE(c.rate_B.isApprox(Eigen::Vector3d(0, 0.75 * M_PI, 0), 1e-12));
  EXPECT_TRUE(f.command(2, 2.0, s).axis_W.isApprox(-Eigen::Vector3d::UnitZ()));
  // Without a later burn a coast holds the last burn's direction.
  const ThrustFollower g(
      {{0.0, {0, 0, 16}}, {1.0, {0, 0, 16}}, {1.0, {0, 0, 0}}, {2.0, {0, 0, 0}}});
  EXPECT_TRUE(g.command(2, 1.5, s).axis_W.isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(ThrustFollower, AnEmptyProfileCommandsNothing) {
  const ThrustFollower f({});
  EXPECT_EQ(f.intervals(), 0u);
  EXPECT_DOUBLE_EQ(f.command(0, 0.0, RobotState{}).thrust, 0.0);
}

}  // namespace
}  // namespace cliffhop::dynamics
