#include "cliffhop/hop/burn_coast.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/dynamics/robot_params.hpp"
#include "cliffhop/dynamics/root_finding.hpp"

namespace cliffhop::hop {
namespace {

constexpr double kMarsG = 3.71;

TEST(BurnCoast, HeadlineHopOfThePaper) {
  // docs/paper-notes.md: ~16 N, ~340 s: burn 1.04 s, burn-out 1.70 m/s, total 1.499 s, 5 g.
  const dynamics::RobotParams r;
  const auto h = burnCoastForRise(r.mass, r.thruster.thrust_max, r.thruster.isp, kMarsG, 1.27);
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->rise, 1.27, 1e-12);
  EXPECT_NEAR(h->burn_time, 1.04, 0.01);
  EXPECT_NEAR(h->burnout_speed, 1.70, 0.01);
  EXPECT_NEAR(h->flight_time, 1.50, 0.005);
  EXPECT_NEAR(h->propellant, 0.005, 2e-5);
}

// docs/physics.md, "The thruster, calibrated": the paper gives no thrust or Isp, only the hop,
// 1.27 m up a wall on Mars in 1.5 s on 5 g of propellant. Solve the burn-coast model for the
// thrust and Isp that meet all three, and check that they are the defaults of ThrusterParams
// (to the digits the defaults keep: 15.99 N, 340.2 s).
TEST(BurnCoast, ThrusterCalibrationIsRederivedFromTheHeadlineHop) {
  const dynamics::RobotParams defaults;
  const double m0 = defaults.mass;
  const double g = dynamics::findBody("mars")->surface_gravity;
  constexpr double kRise = 1.27, kFlightTime = 1.5, kPropellant = 0.005;

  // The burn that spends exactly 5 g at specific impulse isp: thrust = (5 g / tb) isp g0. The
  // inner solve finds the tb whose apex is 1.27 m (the rise falls as the burn lengthens and
  // the thrust with it), the outer one the isp whose flight takes 1.5 s.
  const auto hopOf = [&](double isp, double tb) {
    const double thrust = kPropellant / tb * isp * kStandardGravity;
    return burnCoastForBurnTime(m0, thrust, isp, g, tb);
  };
  const auto burnTimeFor = [&](double isp) {
    const double tb_hover = kPropellant * isp * kStandardGravity / (m0 * g);  // T = m0 g
    const auto f = [&](double tb) { return hopOf(isp, tb).rise - kRise; };
    const double lo = 0.05, hi = 0.95 * tb_hover;
    const dynamics::RootResult r = dynamics::brentRoot(f, lo, hi, f(lo), f(hi), 1e-13);
    EXPECT_TRUE(r.converged);
    return r.x;
  };
  const auto flightTimeMiss = [&](double isp) {
    return hopOf(isp, burnTimeFor(isp)).flight_time - kFlightTime;
  };
  const dynamics::RootResult isp = dynamics::brentRoot(
      flightTimeMiss, 250.0, 450.0, flightTimeMiss(250.0), flightTimeMiss(450.0), 1e-10);
  ASSERT_TRUE(isp.converged);
  const double tb = burnTimeFor(isp.x);
  const double thrust = kPropellant / tb * isp.x * kStandardGravity;
  const BurnCoastHop h = hopOf(isp.x, tb);
  EXPECT_NEAR(h.rise, kRise, 1e-9);
  EXPECT_NEAR(h.flight_time, kFlightTime, 1e-9);
  EXPECT_NEAR(h.propellant, kPropellant, 1e-12);

  // Independently: the thrust's impulse cancels gravity's over the whole flight (at rest at
  // both ends), c ln(m0 / (m0 - 5 g)) = g 1.5 s, which fixes c = Isp g0 alone.
  const double c = g * kFlightTime / -std::log1p(-kPropellant / m0);
  EXPECT_NEAR(isp.x, c / kStandardGravity, 1e-6);

  RecordProperty("calibrated_thrust_n", std::to_string(thrust));
  RecordProperty("calibrated_isp_s", std::to_string(isp.x));
  EXPECT_NEAR(thrust, defaults.thruster.thrust_max, 0.005);  // 15.989 N
  EXPECT_NEAR(isp.x, defaults.thruster.isp, 0.05);           // 340.199 s
  EXPECT_NEAR(tb, 1.043, 5e-4);                              // docs/physics.md: burn 1.043 s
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
  const dynamics::RobotParams r;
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
  const dynamics::RobotParams r;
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
}  // namespace cliffhop::hop
