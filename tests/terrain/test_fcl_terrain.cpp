#include "cliffhop/terrain/fcl_terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cliffhop/core/random.hpp"
#include "cliffhop/terrain/cliff.hpp"

namespace {

using namespace cliffhop::terrain;

const Terrain& smallCliff() {
  static const Terrain t = [] {
    CliffParams p;
    p.width_m = 6.0;
    p.height_m = 10.0;
    p.ledges_per_1000m2 = 30.0;
    p.sites.rating_spines = 8;
    p.sites.rating_resamples = 50;
    return generateCliff(p);
  }();
  return t;
}

/// Points over the inner wall (away from its edges), \p lo..hi out of the surface.
std::vector<Eigen::Vector3d> points(int n, double lo, double hi) {
  const auto& f = smallCliff().heightField();
  cliffhop::Xoshiro256StarStar g(3);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double x = 1.0 + 4.0 * cliffhop::uniform01Fine(g());
    const double z = 1.0 + 8.0 * cliffhop::uniform01Fine(g());
    p.emplace_back(x, f.height(x, z) + lo + (hi - lo) * cliffhop::uniform01Fine(g()), z);
  }
  return p;
}

TEST(FclTerrain, CollisionAgreesWithTheHeightFieldWithinAResolution) {
  const Terrain& t = smallCliff();
  const FclTerrain fcl(t.sharedOctree());
  const double res = t.resolution();
  const double r = 0.15;
  int decided = 0;
  for (const auto& c : points(400, 0.0, 0.6)) {
    const double d = t.heightField().signedDistance(c, nullptr);
    if (d > r + res) {
      EXPECT_FALSE(fcl.sphereCollides(c, r)) << c.transpose() << " d " << d;
      ++decided;
    } else if (d < r - res) {
      EXPECT_TRUE(fcl.sphereCollides(c, r)) << c.transpose() << " d " << d;
      ++decided;
    }
    EXPECT_EQ(t.sphereCollides(c, r), d <= r);
  }
  EXPECT_GT(decided, 250);
}

TEST(FclTerrain, DistanceAgreesWithTheHeightFieldWithinAResolution) {
  const Terrain& t = smallCliff();
  const FclTerrain fcl(t.sharedOctree());
  const double res = t.resolution();
  const auto fcl_clear = fcl.clearance();
  for (const auto& p : points(60, 0.3, 1.5)) {
    const double d_hf = t.heightField().signedDistance(p, nullptr);
    Eigen::Vector3d nearest;
    const double d_sphere = fcl.sphereDistance(p, 0.1, &nearest);
    // A voxel's box reaches up to sqrt(1.5) res beyond the surface it was made from (its
    // centre within res/2 of it, its corners res/2 further in every axis): FCL measures to
    // the boxes, so it is closer by up to that, and farther by at most res/2.
    EXPECT_LT(d_sphere + 0.1, d_hf + 0.5 * res) << p.transpose();
    EXPECT_GT(d_sphere + 0.1, d_hf - 1.25 * res) << p.transpose();
    // The terrain's nearest point comes first and lies on a voxel near the surface.
    EXPECT_NEAR((p - nearest).norm(), d_sphere + 0.1, 1e-6);
    Eigen::Vector3d g_fcl, g_hf;
    EXPECT_NEAR(fcl_clear(p, &g_fcl), d_sphere + 0.1, 1e-6);
    (void)t.heightField().signedDistance(p, &g_hf);
    // Away from the nearest voxel (a box corner or edge as often as a face), so only in the
    // same half-space as the surface normal direction of the height field.
    EXPECT_NEAR(g_fcl.norm(), 1.0, 1e-9);
    EXPECT_GT(g_fcl.dot(g_hf), 0.0);
  }
  // Overlap: FCL reports -1.
  const auto inside = points(1, 0.02, 0.02)[0];
  EXPECT_LT(fcl.sphereDistance(inside, 0.15), 0.0);
}

}  // namespace
