#include "cliffhop/hop/vertical_reach.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cliffhop/dynamics/body.hpp"

namespace cliffhop::hop {
namespace {

TEST(VerticalReach, MarsFiveGramsIsTheHeadline) {
  const dynamics::RobotParams r;
  const VerticalReach h =
      verticalReach(r, dynamics::GravityField::of(*dynamics::findBody("mars")), 0.005);
  EXPECT_TRUE(h.lifts);
  EXPECT_FALSE(h.escapes);
  EXPECT_NEAR(h.rise, 1.27, 0.005);
  EXPECT_NEAR(h.flight_time, 1.5, 0.01);
}

TEST(VerticalReach, InverseSquareMatchesUniformForShortHops) {
  // On Mars with inverse-square gravity (GM/R^2 = 3.728 vs 3.71) a 1 m hop is the same to
  // within the ratio of the two surface gravities.
  const dynamics::RobotParams r;
  dynamics::Body mars = *dynamics::findBody("mars");
  const VerticalReach u = verticalReach(
      r, dynamics::GravityField::uniform(mars.gm / std::pow(mars.mean_radius, 2)), 0.005);
  const VerticalReach i =
      verticalReach(r, dynamics::GravityField::inverseSquare(mars.gm, mars.mean_radius), 0.005);
  EXPECT_NEAR(i.rise / u.rise, 1.0, 1e-5);
  EXPECT_NEAR(i.flight_time / u.flight_time, 1.0, 1e-5);
}

TEST(VerticalReach, PhobosHopCurvesAndEnergyIsConserved) {
  const dynamics::RobotParams r;
  const dynamics::Body phobos = *dynamics::findBody("phobos");
  const dynamics::GravityField g = dynamics::GravityField::of(phobos);
  const VerticalReach h = verticalReach(r, g, 0.005);
  ASSERT_FALSE(h.escapes);
  // Energy from burn-out to apex.
  const double e_b =
      0.5 * h.burnout_speed * h.burnout_speed + g.potential({0, 0, h.burnout_height});
  const double e_a = g.potential({0, 0, h.rise});
  EXPECT_NEAR(e_a / e_b, 1.0, 1e-9);
  // Weaker gravity aloft: higher than the uniform-g parabola would say, kilometres up.
  const VerticalReach flat =
      verticalReach(r, dynamics::GravityField::uniform(phobos.surface_gravity), 0.005);
  EXPECT_GT(h.rise, 1000.0);
  EXPECT_GT(h.rise, flat.rise);
}

TEST(VerticalReach, EscapeIsFlagged) {
  const dynamics::RobotParams r;
  const VerticalReach h =
      verticalReach(r, dynamics::GravityField::of(*dynamics::findBody("phobos")), 0.05);
  EXPECT_TRUE(h.escapes);
  EXPECT_TRUE(std::isinf(h.rise));
  EXPECT_GE(h.burnout_speed, h.escape_speed);
}

TEST(VerticalReach, NoLiftNoRise) {
  dynamics::RobotParams r;
  r.thruster.thrust_max = 5.0;  // weight on Mars is 11.1 N
  const VerticalReach h = verticalReach(r, dynamics::GravityField::uniform(3.71), 0.005);
  EXPECT_FALSE(h.lifts);
  EXPECT_EQ(h.rise, 0.0);
}

}  // namespace
}  // namespace cliffhop::hop
