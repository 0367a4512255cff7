// The flat wall's grid: its own queries against the site source's generic ones over the same
// sites, and sites made only as they are looked at.
#include "cliffhop/planner/flat_wall_sites.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cliffhop/core/random.hpp"
#include "cliffhop/planner/fixed_gait.hpp"

namespace cliffhop::planner {
namespace {

FlatWallSites grid(double top_m, double spacing_m) {
  return {-0.5, 2.0, -0.2, top_m, spacing_m, formation::GripCapacity::isotropic(40.0, 0.1)};
}

TEST(FlatWallSites, ItsQueriesFindWhatTheGenericOnesFind) {
  const FlatWallSites w = grid(6.0, 0.05);
  Xoshiro256StarStar g(11);
  std::vector<std::uint32_t> a, b;
  for (int t = 0; t < 300; ++t) {
    const auto u = [&] { return uniform01Fine(g()); };
    // Anywhere round the wall, and exactly halfway between grid points (ties).
    Eigen::Vector3d p(-1.0 + 3.5 * u(), 0.2 * (u() - 0.5), -1.0 + 8.0 * u());
    if (t % 3 == 0) p = Eigen::Vector3d(-0.5 + 0.025 * (1 + 2 * (t % 40)), 0.0, 0.025 * (t % 90));
    const double r = 0.01 + 0.4 * u();
    EXPECT_EQ(w.nearestUsable(p, r), w.SiteSource::nearestUsable(p, r)) << p.transpose();
    w.inBand(p.z() - r, p.z() + r, a);
    w.SiteSource::inBand(p.z() - r, p.z() + r, b);
    EXPECT_EQ(a, b);
    w.nearAlongWall(p.x(), p.z(), r, a);
    w.SiteSource::nearAlongWall(p.x(), p.z(), r, b);
    std::erase_if(b, [&](std::uint32_t i) {
      return std::hypot(w.site(i).position.x() - p.x(), w.site(i).position.z() - p.z()) > r;
    });
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
  }
}

TEST(FlatWallSites, TheGaitUpATallWallMakesOnlyTheSitesItLooksAt) {
  const FlatWallSites w = grid(254.0, 0.01);  // 251 x 25421 sites
  EXPECT_EQ(w.sitesMade(), 0U);
  const PlanResult r = planFixedGait(defaultScenario(), w, 10.0);
  ASSERT_TRUE(r.solved()) << r.reason;
  // A site of 96 bytes each: made whole, the wall would take 600 MB.
  EXPECT_GT(w.sitesMade(), 0U);
  EXPECT_LT(w.sitesMade(), w.size() / 100);
  // Made as they would have been made all at once.
  const FlatWallSites small = grid(12.0, 0.01);
  ASSERT_FALSE(r.plan.start_sites.empty());
  for (const long s : r.plan.start_sites) {
    ASSERT_GE(s, 0);
    const auto i = static_cast<std::size_t>(s);
    EXPECT_EQ(w.site(i).position, small.site(i).position);
  }
}

}  // namespace
}  // namespace cliffhop::planner
