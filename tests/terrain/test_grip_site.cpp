#include "cliffhop/terrain/grip_site.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include <Eigen/Geometry>

namespace {

using namespace cliffhop::terrain;

std::vector<RegionClass> classesWith(double shear) {
  RegionClass c{"rock", {}, {}};
  c.rating.shear_capacity = shear;
  c.rating.pull_off_capacity = 0.1 * shear;
  c.rating.force_mean = 1.2 * shear;
  c.rating.force_p05 = shear;
  c.rating.friction = 0.15;
  return {c};
}

TEST(GripSite, FrameOfAVerticalWallIsTheWallFrame) {
  const Eigen::Matrix3d f = siteFrame(Eigen::Vector3d::UnitY());
  EXPECT_NEAR((f - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  for (const Eigen::Vector3d& n :
       {Eigen::Vector3d(0.3, 0.8, -0.5), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0.01, -1)}) {
    const Eigen::Matrix3d g = siteFrame(n);
    EXPECT_NEAR((g.transpose() * g - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
    EXPECT_NEAR(g.determinant(), 1.0, 1e-9);
    EXPECT_NEAR((g.col(1) - n.normalized()).norm(), 0.0, 1e-12);
  }
}

TEST(GripSite, OverhangsHoldOnlyByPullOff) {
  const auto classes = classesWith(80.0);
  SiteParams sp;
  sp.min_holding_force = 10.0;
  const GripSite wall = makeSite({0, 0, 0}, Eigen::Vector3d::UnitY(), 0, classes, sp);
  EXPECT_NEAR(wall.weight_capacity, 80.0, 1e-9);
  EXPECT_TRUE(wall.usable);
  EXPECT_NEAR(wall.slope, 0.5 * cliffhop::kPi, 1e-12);
  // A roof: the weight pulls straight out of the rock, 10 % of shear.
  const GripSite roof = makeSite({0, 0, 0}, -Eigen::Vector3d::UnitZ(), 0, classes, sp);
  EXPECT_NEAR(roof.weight_capacity, 8.0, 1e-9);
  EXPECT_FALSE(roof.usable);
  EXPECT_NEAR(roof.slope, cliffhop::kPi, 1e-12);
  // Leaning out 30 deg beyond vertical: between the two.
  const double a = 30.0 * cliffhop::kDegToRad;
  const GripSite lean =
      makeSite({0, 0, 0}, Eigen::Vector3d(0, std::cos(a), -std::sin(a)), 0, classes, sp);
  EXPECT_LT(lean.weight_capacity, wall.weight_capacity);
  EXPECT_GT(lean.weight_capacity, roof.weight_capacity);
  // A ledge top: the rock bears the weight.
  const GripSite floor = makeSite({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0, classes, sp);
  EXPECT_TRUE(std::isinf(floor.weight_capacity));
  EXPECT_TRUE(floor.usable);
}

TEST(GripSite, SmoothRockIsUnusable) {
  const auto classes = classesWith(0.0);
  const GripSite s = makeSite({0, 0, 0}, Eigen::Vector3d::UnitZ(), 0, classes, SiteParams{});
  EXPECT_FALSE(s.usable);
}

TEST(GripSite, CapacityAlongUsesTheSiteFrame) {
  const auto classes = classesWith(50.0);
  const double a = 20.0 * cliffhop::kDegToRad;  // leaning back 20 deg from vertical
  const Eigen::Vector3d n(0, std::cos(a), std::sin(a));
  const GripSite s = makeSite({0, 0, 0}, n, 0, classes, SiteParams{});
  const Eigen::Vector3d down_slope = siteFrame(n).col(2) * -1.0;
  EXPECT_NEAR(siteCapacityAlong(s, classes[0].rating, down_slope), 50.0, 1e-9);
  EXPECT_EQ(siteCapacityAlong(s, classes[0].rating, -down_slope), 0.0);  // up the wall
}

TEST(GripSite, RegionClassesAreRatedOnce) {
  std::vector<RegionClass> c{{"rough", {}, {}}, {"slab", {}, {}}};
  c[0].micro.roughness = 5e-6;
  c[1].micro.roughness = 3e-7;
  SiteParams sp;
  sp.rating_spines = 24;
  sp.rating_resamples = 200;
  rateRegionClasses(c, MicrospineParams{}, sp);
  EXPECT_GT(c[0].rating.shear_capacity, 100.0);
  EXPECT_EQ(c[1].rating.engaged_mean, 0.0);
  EXPECT_EQ(c[1].rating.shear_capacity, 0.0);
  sp.rating_resamples = 0;
  try {
    rateRegionClasses(c, MicrospineParams{}, sp);
    FAIL();
  } catch (const cliffhop::InputError& e) {
    EXPECT_EQ(e.key(), "rating_resamples");
  }
}

TEST(GripSite, SpreadSitesKeepsOnePerCube) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 100; ++i) {
    for (int k = 0; k < 100; ++k) p.emplace_back(0.01 * i + 0.005, 0.0, 0.01 * k + 0.005);
  }
  const auto chosen = spreadSites(p, 0.25);
  EXPECT_EQ(chosen.size(), 16U);
  std::set<std::size_t> unique(chosen.begin(), chosen.end());
  EXPECT_EQ(unique.size(), chosen.size());
  EXPECT_EQ(spreadSites(p, 0.25), chosen);
}

}  // namespace
