#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/stance_checker.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cliffhop::planner {
namespace {

using ::testing::HasSubstr;

// The paper's square on a flat wall of sites every 0.25 m, each holding `shear` newtons.
// The stiff, pretensioned X (examples/mars-4-taut-x.yaml): its anchors carry the tethers'
// pull besides their weight.
Scenario tautX() {
  Scenario s = defaultScenario();
  s.tethers.stiffness = 200.0;
  s.tethers.rest_length = 1.0;
  s.tethers.max_length = 2.5;
  return s;
}

struct WallStance {
  Scenario scenario = tautX();
  FlatWallSites sites;
  std::vector<std::uint32_t> stance;
  explicit WallStance(double shear)
      : sites(-1.0, 3.0, -1.0, 4.0, 0.25, formation::GripCapacity::isotropic(shear, 0.1)) {
    for (const auto& p : scenario.formation.positions) {
      stance.push_back(*sites.nearestUsable(Eigen::Vector3d(p.x(), 0.0, p.z()), 0.01));
    }
  }
};

TEST(StanceChecker, ThePapersSquareHoldsWithGoodGrips) {
  const WallStance s(40.0);
  const StanceChecker check(s.scenario, s.sites);
  const StanceVerdict v = check.check(s.stance, 3.0, 0);
  ASSERT_TRUE(v.valid()) << v.reason;
  // Each anchor carries at least its own weight, 11.1 N of its 40 N (the top ones more: the
  // pre-tensioned X pulls them down towards the hub).
  EXPECT_GT(v.equilibrium_margin, 1.0);
  EXPECT_LT(v.equilibrium_margin, 40.0 / 11.13);
  // Robot 1 about to hop: three anchors hold four weights.
  const StanceVerdict h = check.check(s.stance, 3.0, 0b0001);
  ASSERT_TRUE(h.valid()) << h.reason;
  EXPECT_LT(h.contingency_margin, h.equilibrium_margin);
}

TEST(StanceChecker, AGripThatHoldsTheStanceButNotAFallIsRejected) {
  // 25 N: enough for the stance (the top robots carry 21.5 N), not for a top robot's fall.
  const WallStance s(25.0);
  const StanceChecker check(s.scenario, s.sites);
  EXPECT_TRUE(check.check(s.stance, 3.0, 0).valid());
  const StanceVerdict v = check.check(s.stance, 3.0, 0b0001);
  EXPECT_FALSE(v.valid());
  EXPECT_THAT(v.reason, HasSubstr("contingency"));
}

TEST(StanceChecker, OverloadedAndOverstretchedStancesAreRejected) {
  WallStance weak(5.0);
  EXPECT_THAT(StanceChecker(weak.scenario, weak.sites).check(weak.stance, 3.0, 0).reason,
              HasSubstr("overloaded"));
  WallStance far(30.0);
  far.stance[0] = *far.sites.nearestUsable(Eigen::Vector3d(1.5, 0, 4.0), 0.01);  // 4 m up
  const StanceVerdict v = StanceChecker(far.scenario, far.sites).check(far.stance, 3.0, 0);
  EXPECT_FALSE(v.valid());
  WallStance overlap(30.0);
  overlap.stance[1] = overlap.stance[0];
  EXPECT_THAT(StanceChecker(overlap.scenario, overlap.sites).check(overlap.stance, 3.0, 0).reason,
              HasSubstr("overlap"));
}

// Each way a stance fails has its own code; the words stay what they were.

TEST(StanceChecker, OverlappingRobotsAreRobotsOverlap) {
  WallStance s(30.0);
  s.stance[2] = s.stance[0];
  const StanceVerdict v = StanceChecker(s.scenario, s.sites).check(s.stance, 3.0, 0);
  EXPECT_FALSE(v.valid());
  EXPECT_EQ(v.code, StanceCode::kRobotsOverlap);
  EXPECT_EQ(v.reason, "robots 1 and 3 overlap");
}

TEST(StanceChecker, RobotsFartherApartThanTheirTetherIsTetherOverStretched) {
  // A chain ties robot 1 to robot 2 below it: 4 m apart, beyond the 2.5 m stop. Not an error
  // of the input, a stance that is not one.
  WallStance s(30.0);
  s.scenario.tethers.topology = formation::TetherTopology::kChain;
  s.stance[0] = *s.sites.nearestUsable(Eigen::Vector3d(1.5, 0, 4.0), 0.01);
  StanceVerdict v;
  ASSERT_NO_THROW(v = StanceChecker(s.scenario, s.sites).check(s.stance, 3.0, 0));
  EXPECT_FALSE(v.valid());
  EXPECT_EQ(v.code, StanceCode::kTetherOverStretched);
  EXPECT_EQ(v.reason,
            "tethers: put robots 1 and 2 4 m apart, stretching their tether beyond max_length_m "
            "(2.5 m)");
}

TEST(StanceChecker, AHubThatCannotReachEveryRobotIsEquilibriumOverStretched) {
  // The star's hub would have to be within 2.5 m of robots 6.4 m apart.
  WallStance s(30.0);
  s.stance[0] = *s.sites.nearestUsable(Eigen::Vector3d(3.0, 0, 4.0), 0.01);
  s.stance[3] = *s.sites.nearestUsable(Eigen::Vector3d(-1.0, 0, -1.0), 0.01);
  const StanceVerdict v = StanceChecker(s.scenario, s.sites).check(s.stance, 3.0, 0);
  EXPECT_EQ(v.code, StanceCode::kEquilibriumOverStretched);
  // The hub sits between robots 1 and 4: some tether from it is longer than its stop.
  EXPECT_THAT(v.reason, ::testing::MatchesRegex(
                            "in equilibrium the tether from the hub to robot [1-4] is [0-9.]+ m "
                            "long, beyond tethers\\.max_length_m \\(2\\.5 m\\)"));
  const std::size_t at = v.reason.find(" is ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::stod(v.reason.substr(at + 4)), 2.5);
}

TEST(StanceChecker, AWeakGripIsAnchorOverloadedInEquilibrium) {
  // 5 N holds less than a robot's own 11.1 N weight.
  const WallStance s(5.0);
  const StanceVerdict v = StanceChecker(s.scenario, s.sites).check(s.stance, 3.0, 0);
  EXPECT_EQ(v.code, StanceCode::kAnchorOverloaded);
  EXPECT_THAT(v.reason, HasSubstr("'s grip is overloaded in equilibrium"));
  EXPECT_LT(v.equilibrium_margin, 1.0);
}

TEST(StanceChecker, AnAnchorPulledOffByAHangingRobotIsContingencyAnchorOverloaded) {
  // 25 N holds the stance, not robot 1 hanging from the hub.
  const WallStance s(25.0);
  const StanceChecker check(s.scenario, s.sites);
  EXPECT_EQ(check.check(s.stance, 3.0, 0).code, StanceCode::kValid);
  const StanceVerdict v = check.check(s.stance, 3.0, 0b0001);
  EXPECT_EQ(v.code, StanceCode::kContingencyAnchorOverloaded);
  EXPECT_TRUE(isContingency(v.code));
  EXPECT_EQ(v.reason.rfind(std::string(kContingencyWords) + ", robot ", 0), 0u) << v.reason;
  EXPECT_THAT(v.reason, HasSubstr(" lets go"));
}

TEST(StanceChecker, ASnatchTheAnchorsCannotHoldIsACatchFailure) {
  // The paper's X on 30-spine grips holds robot 1 hanging, not the snatch of its fall.
  const Scenario scenario = defaultScenario();
  const FlatWallSites sites(
      -1.0, 3.0, -1.0, 4.0, 0.25,
      formation::GripCapacity::isotropic(30.0 * scenario.microspines.capacity_mean,
                                         scenario.microspines.pull_off_fraction));
  std::vector<std::uint32_t> stance;
  for (const auto& p : scenario.formation.positions) {
    stance.push_back(*sites.nearestUsable(Eigen::Vector3d(p.x(), 0.0, p.z()), 0.01));
  }
  StanceOptions o;
  o.dynamic_catch = true;
  EXPECT_TRUE(StanceChecker(scenario, sites).check(stance, 3.0, 0b0001).valid());
  const StanceVerdict v = StanceChecker(scenario, sites, o).check(stance, 3.0, 0b0001);
  EXPECT_FALSE(v.valid());
  EXPECT_THAT(v.code,
              ::testing::AnyOf(StanceCode::kCatchFailed, StanceCode::kCatchAnchorOverloaded));
  EXPECT_TRUE(isContingency(v.code));
  EXPECT_EQ(v.reason.rfind("dynamic catch: ", 0), 0u) << v.reason;
}

TEST(StanceChecker, CodesHaveShortNames) {
  EXPECT_STREQ(toString(StanceCode::kValid), "valid");
  EXPECT_STREQ(toString(StanceCode::kTetherOverStretched), "tether_over_stretched");
  EXPECT_STREQ(toString(StanceCode::kContingencyAnchorOverloaded), "contingency_anchor_overloaded");
  EXPECT_FALSE(isContingency(StanceCode::kAnchorOverloaded));
  EXPECT_TRUE(isContingency(StanceCode::kCatchFailed));
}

}  // namespace
}  // namespace cliffhop::planner
