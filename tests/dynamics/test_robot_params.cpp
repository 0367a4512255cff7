#include "cliffhop/dynamics/robot_params.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/dynamics/body.hpp"

namespace cliffhop::dynamics {
namespace {

// Closed form of a vertical full-thrust burn of duration tb followed by a coast to the apex in
// uniform gravity g, with the mass falling as dm/dt = -T/(Isp g0) (Tsiolkovsky with gravity).
struct BurnCoast {
  double rise, time, propellant;
};
BurnCoast burnCoast(double m0, double thrust, double isp, double g, double tb) {
  const double c = isp * kStandardGravity;
  const double mdot = thrust / c;
  const double mb = m0 - mdot * tb;
  const double v = c * std::log(m0 / mb) - g * tb;
  const double h_burn = c * (tb + (mb / mdot) * std::log(mb / m0)) - 0.5 * g * tb * tb;
  return {h_burn + v * v / (2.0 * g), tb + v / g, mdot * tb};
}

TEST(RobotParams, DefaultsArePapers) {
  const RobotParams r;
  EXPECT_DOUBLE_EQ(r.mass, 3.0);
  EXPECT_DOUBLE_EQ(r.diameter, 0.3);
  EXPECT_DOUBLE_EQ(r.propellant, 1.0);
  EXPECT_DOUBLE_EQ(r.dryMass(), 2.0);
  EXPECT_NEAR(r.inertia, 0.4 * r.mass * r.radius() * r.radius(), 1e-12);  // solid sphere
  EXPECT_NO_THROW(r.validate());
}

TEST(RobotParams, ThrusterDefaultsReproduceTheHeadlineHop) {
  // Paper: 1.27 m up a vertical wall on Mars in about 1.5 s on 5 g. Find the burn that rises
  // exactly 1.27 m (bisection on the burn time) and check time and propellant.
  const RobotParams r;
  const double g = findBody("mars")->surface_gravity;
  double lo = 0.0, hi = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (burnCoast(r.mass, r.thruster.thrust_max, r.thruster.isp, g, mid).rise < 1.27 ? lo : hi) = mid;
  }
  const BurnCoast h = burnCoast(r.mass, r.thruster.thrust_max, r.thruster.isp, g, lo);
  EXPECT_NEAR(h.rise, 1.27, 1e-9);
  EXPECT_NEAR(h.time, 1.5, 0.005);
  EXPECT_NEAR(h.propellant, 0.005, 0.00002);
}

TEST(RobotParams, RejectsPropellantHeavierThanTheRobot) {
  RobotParams r;
  r.propellant = 3.0;
  try {
    r.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "propellant_kg");
  }
}

TEST(RobotParams, RejectsInertiaNoRigidSphereHas) {
  RobotParams r;
  r.inertia = 0.05;  // > (2/3) m r^2 = 0.045
  try {
    r.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "inertia_kg_m2");
    EXPECT_NE(std::string(e.what()).find("thin spherical shell"), std::string::npos);
  }
}

}  // namespace
}  // namespace cliffhop::dynamics
