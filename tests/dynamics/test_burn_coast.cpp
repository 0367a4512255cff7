#include "cliffhop/dynamics/burn_coast.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/dynamics/robot_params.hpp"

namespace cliffhop::dynamics {
namespace {

constexpr double kMarsG = 3.71;

TEST(BurnCoast, HeadlineHopOfThePaper) {
  // docs/paper-notes.md: ~16 N, ~340 s: burn 1.04 s, burn-out 1.70 m/s, total 1.499 s, 5 g.
  const RobotParams r;
  const auto h = burnCoastForRise(r.mass, r.thruster.thrust_max, r.thruster.isp, kMarsG, 1.27);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->rise, 1.27, 1e-12);
  EXPECT_NEAR(h->burn_time, 1.04, 0.01);
  EXPECT_NEAR(h->burnout_speed, 1.70, 0.01);
  EXPECT_NEAR(h->flight_time, 1.50, 0.005);
  EXPECT_NEAR(h->propellant, 0.005, 2e-5);
}

TEST(BurnCoast, ConstantMassLimitMatchesTheTextbookParabola) {
  // With a huge Isp the mass hardly changes: a = T/m - g, h = a tb^2/2 (1 + a/g).
  const double m = 3.0, T = 16.0, tb = 0.8;
  const auto h = burnCoastForBurnTime(m, T, 1e9, kMarsG, tb);
  const double a = T / m - kMarsG;
  EXPECT_NEAR(h.burnout_speed, a * tb, 1e-6);
  EXPECT_NEAR(h.rise, 0.5 * a * tb * tb * (1.0 + a / kMarsG), 1e-6);
}

TEST(BurnCoast, GravityLossesMatchTheNotesFormula) {
  // For constant mass, delta-v = sqrt(2 g d) sqrt(n / (n - 1)), n the thrust-to-weight ratio.
  for (double n : {1.5, 2.0, 5.0, 50.0}) {
    const double m = 3.0, T = n * m * kMarsG, d = 2.0;
    const auto h = burnCoastForRise(m, T, 1e9, kMarsG, d);
    ASSERT_TRUE(h.has_value());
    const double dv = T / m * h->burn_time;
    EXPECT_NEAR(dv, std::sqrt(2.0 * kMarsG * d) * std::sqrt(n / (n - 1.0)), 1e-5) << n;
  }
}

TEST(BurnCoast, NeverBeatsTheImpulsiveBound) {
  const RobotParams r;
  for (double d : {0.1, 0.5, 1.27, 3.0, 10.0, 40.0}) {
    const auto h = burnCoastForRise(r.mass, r.thruster.thrust_max, r.thruster.isp, kMarsG, d);
    ASSERT_TRUE(h.has_value()) << d;
    const double bound = impulsivePropellantBound(r.mass, r.thruster.isp, kMarsG, d);
    EXPECT_GT(h->propellant, bound) << d;
  }
  // The notes: 2.76 g at 340 s for 1.27 m on Mars.
  EXPECT_NEAR(impulsivePropellantBound(3.0, 340.0, kMarsG, 1.27), 0.00276, 0.00001);
}

TEST(BurnCoast, LongerHopsCostLessPerMetre) {
  // docs/paper-notes.md: about 3.9 g/m at 1.27 m and 2.6 g/m at 3 m with the same thruster.
  const RobotParams r;
  const auto a = burnCoastForRise(r.mass, r.thruster.thrust_max, r.thruster.isp, kMarsG, 1.27);
  const auto b = burnCoastForRise(r.mass, r.thruster.thrust_max, r.thruster.isp, kMarsG, 3.0);
  EXPECT_NEAR(a->propellant / 1.27 * 1000.0, 3.9, 0.05);
  EXPECT_NEAR(b->propellant / 3.0 * 1000.0, 2.6, 0.1);
}

TEST(BurnCoast, ThrustToWeightOfOneOrLessIsInfeasible) {
  EXPECT_FALSE(burnCoastForRise(3.0, 3.0 * kMarsG, 340.0, kMarsG, 1.0).has_value());
  EXPECT_FALSE(burnCoastForRise(3.0, 0.5 * 3.0 * kMarsG, 340.0, kMarsG, 1.0).has_value());
  EXPECT_TRUE(burnCoastForRise(3.0, 1.01 * 3.0 * kMarsG, 340.0, kMarsG, 1.0).has_value());
}

TEST(BurnCoast, PropellantIsFlowTimesBurn) {
  const auto h = burnCoastForBurnTime(3.0, 16.0, 340.0, kMarsG, 1.0);
  EXPECT_NEAR(h.propellant, 16.0 / (340.0 * kStandardGravity), 1e-15);
}

}  // namespace
}  // namespace cliffhop::dynamics
