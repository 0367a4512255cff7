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
      : sites(-1.0, 3.0, -1.0, 4.0, 0.25, dynamics::GripCapacity::isotropic(shear, 0.1)) {
    for (const auto& p : scenario.formation.positions) {
      stance.push_back(*sites.nearestUsable(Eigen::Vector3d(p.x(), 0.0, p.z()), 0.01));
    }
  }
};

TEST(StanceChecker, ThePapersSquareHoldsWithGoodGrips) {
  const WallStance s(40.0);
  const StanceChecker check(s.scenario, s.sites);
  const StanceVerdict v = check.check(s.stance, 3.0, 0);
  ASSERT_TRUE(v.valid) << v.reason;
  // Each anchor carries at least its own weight, 11.1 N of its 40 N (the top ones more: the
  // pre-tensioned X pulls them down towards the hub).
  EXPECT_GT(v.equilibrium_margin, 1.0);
  EXPECT_LT(v.equilibrium_margin, 40.0 / 11.13);
  // Robot 1 about to hop: three anchors hold four weights.
  const StanceVerdict h = check.check(s.stance, 3.0, 0b0001);
  ASSERT_TRUE(h.valid) << h.reason;
  EXPECT_LT(h.contingency_margin, h.equilibrium_margin);
}

TEST(StanceChecker, AGripThatHoldsTheStanceButNotAFallIsRejected) {
  // 25 N: enough for the stance (the top robots carry 21.5 N), not for a top robot's fall.
  const WallStance s(25.0);
  const StanceChecker check(s.scenario, s.sites);
  EXPECT_TRUE(check.check(s.stance, 3.0, 0).valid);
  const StanceVerdict v = check.check(s.stance, 3.0, 0b0001);
  EXPECT_FALSE(v.valid);
  EXPECT_THAT(v.reason, HasSubstr("contingency"));
}

TEST(StanceChecker, OverloadedAndOverstretchedStancesAreRejected) {
  WallStance weak(5.0);
  EXPECT_THAT(StanceChecker(weak.scenario, weak.sites).check(weak.stance, 3.0, 0).reason,
              HasSubstr("overloaded"));
  WallStance far(30.0);
  far.stance[0] = *far.sites.nearestUsable(Eigen::Vector3d(1.5, 0, 4.0), 0.01);  // 4 m up
  const StanceVerdict v = StanceChecker(far.scenario, far.sites).check(far.stance, 3.0, 0);
  EXPECT_FALSE(v.valid);
  WallStance overlap(30.0);
  overlap.stance[1] = overlap.stance[0];
  EXPECT_THAT(StanceChecker(overlap.scenario, overlap.sites).check(overlap.stance, 3.0, 0).reason,
              HasSubstr("overlap"));
}

}  // namespace
}  // namespace cliffhop::planner
