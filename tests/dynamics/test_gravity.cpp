#include "cliffhop/dynamics/gravity.hpp"

#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::dynamics {
namespace {

TEST(Gravity, UniformIsConstantDown) {
  const auto g = GravityField::uniform(3.71);
  EXPECT_TRUE(g.isUniform());
  EXPECT_EQ(g.acceleration({5, 2, 100}), Eigen::Vector3d(0, 0, -3.71));
  EXPECT_DOUBLE_EQ(g.potential({0, 0, 2}), 7.42);
  EXPECT_TRUE(std::isinf(g.escapeSpeed()));
}

TEST(Gravity, InverseSquareMatchesSurfaceValueAndFallsOff) {
  const Body phobos = *findBody("phobos");
  const auto g = GravityField::of(phobos);
  EXPECT_FALSE(g.isUniform());
  EXPECT_NEAR(g.acceleration(Eigen::Vector3d::Zero()).z(),
              -phobos.gm / std::pow(phobos.mean_radius, 2), 1e-15);
  // At one radius up, a quarter.
  const Eigen::Vector3d up(0, 0, phobos.mean_radius);
  EXPECT_NEAR(g.acceleration(up).norm() / g.surfaceGravity(), 0.25, 1e-12);
  EXPECT_NEAR(g.escapeSpeed(), phobos.escapeSpeed(), 1e-12);
}

TEST(Gravity, AccelerationIsMinusGradientOfPotential) {
  const auto g = GravityField::inverseSquare(7.087e5, 11.08e3);
  const Eigen::Vector3d p(120.0, -30.0, 450.0);
  const double h = 1e-3;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(i) = h;
    const double grad = (g.potential(p + e) - g.potential(p - e)) / (2 * h);
    EXPECT_NEAR(-grad, g.acceleration(p)(i), 1e-10) << i;
  }
}

TEST(Gravity, BadParametersAreInputErrors) {
  EXPECT_THROW((void)GravityField::uniform(0.0), InputError);
  EXPECT_THROW((void)GravityField::inverseSquare(1.0, -1.0), InputError);
}

}  // namespace
}  // namespace cliffhop::dynamics
