#include "cliffhop/dynamics/body.hpp"

#include <gtest/gtest.h>

namespace cliffhop::dynamics {
namespace {

TEST(Body, KnownBodiesIncludeThePapersAndEarth) {
  for (const char* name : {"mars", "moon", "ceres", "phobos", "earth"}) {
    EXPECT_TRUE(findBody(name).has_value()) << name;
  }
  EXPECT_TRUE(findBody("MARS").has_value());
  EXPECT_FALSE(findBody("europa").has_value());
}

TEST(Body, SurfaceGravityIsGmOverRSquared) {
  // One consistent set: the uniform model's g is the inverse-square model's GM/R^2 at the
  // start, to the 4 digits the table keeps, or one of the three is mistyped (body.cpp).
  for (const Body& b : knownBodies()) {
    const double g_point = b.gm / (b.mean_radius * b.mean_radius);
    EXPECT_NEAR(g_point / b.surface_gravity, 1.0, 1e-3) << b.name;
  }
  // The default body is Mars, the same values.
  const Body mars = *findBody("mars");
  EXPECT_EQ(Body{}.surface_gravity, mars.surface_gravity);
  EXPECT_EQ(Body{}.gm, mars.gm);
  EXPECT_EQ(Body{}.mean_radius, mars.mean_radius);
}

TEST(Body, EscapeSpeedsMatchPublishedValues) {
  // docs/paper-notes.md: Ceres about 0.51 km/s, Phobos about 11.4 m/s.
  EXPECT_NEAR(findBody("ceres")->escapeSpeed(), 516.0, 10.0);
  EXPECT_NEAR(findBody("phobos")->escapeSpeed(), 11.3, 0.3);
  EXPECT_NEAR(findBody("moon")->escapeSpeed(), 2376.0, 10.0);
  EXPECT_NEAR(findBody("mars")->escapeSpeed(), 5027.0, 10.0);  // 5022 at the equator
}

TEST(Body, SmallBodiesUseInverseSquareGravity) {
  EXPECT_EQ(findBody("phobos")->gravity_model, GravityModel::kInverseSquare);
  EXPECT_EQ(findBody("mars")->gravity_model, GravityModel::kUniform);
  EXPECT_EQ(Body{}.name, "mars");
}

TEST(Body, NamesListForMessages) {
  EXPECT_EQ(knownBodyNames(), "mars, moon, ceres, phobos, earth");
}

}  // namespace
}  // namespace cliffhop::dynamics
