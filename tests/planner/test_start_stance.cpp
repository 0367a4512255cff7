#include "cliffhop/planner/start_stance.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "masked_wall.hpp"

namespace cliffhop::planner {
namespace {

using ::testing::HasSubstr;

// Where each robot of a stance grips, on the wall (x, z) [m].
std::vector<Eigen::Vector3d> placesOf(const SiteSource& sites, const StartStance& st) {
  std::vector<Eigen::Vector3d> out;
  for (std::uint32_t s : st.sites) out.push_back(sites.site(s).position);
  return out;
}

TEST(StartStance, TheLayoutStandsWhereItIsPutWhenItCan) {
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 6.0, -0.5, 4.0, 0.05, {});
  const StartStance st = findStartStance(s, wall);
  ASSERT_TRUE(st.found()) << st.reason;
  EXPECT_EQ(st.shift_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(st.tried, 1u);
  const auto at = placesOf(wall, st);
  for (std::size_t r = 0; r < at.size(); ++r) {
    EXPECT_NEAR(at[r].x(), s.formation.positions[r].x(), 0.026) << r;
    EXPECT_NEAR(at[r].z(), s.formation.positions[r].z(), 0.026) << r;
  }
}

TEST(StartStance, TheLayoutMovesAlongTheFootPastBareRock) {
  // Bare rock from x = -1 to 3 m up to 2 m: the paper's square (x 0 to 1.5) has no site. The
  // nearest place along the foot where all four grip puts its left column just past 3 m, at
  // the lowest row of sites, and the stance found is valid.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 8.0, 0.0, 4.0, 0.05, {{-2.0, 3.0, -1.0, 2.0}});
  const StartStance st = findStartStance(s, wall);
  ASSERT_TRUE(st.found()) << st.reason;
  EXPECT_GT(st.tried, 1u);
  EXPECT_NEAR(st.shift_W.z(), 0.0, 1e-12);  // the foot: the lowest row of sites
  for (const Eigen::Vector3d& p : placesOf(wall, st)) EXPECT_GE(p.x(), 3.0);
  // Nearest first: one step farther left would put a robot on the bare rock.
  EXPECT_LT(st.shift_W.x(), 3.0 + 0.35 + 0.25 + 1e-9);
  const StanceChecker checker(s, wall);
  EXPECT_TRUE(checker.check(st.sites, s.robot.mass, 0).valid());
}

TEST(StartStance, APlaceAlreadyTriedIsAvoided) {
  // The layout stands where it is put; told to avoid that place and one 3.5 m along, the
  // start is the nearest place at least avoid_radius_m from both, still at the foot.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-6.0, 8.0, -0.5, 4.0, 0.05, {});
  StartSearch o;
  o.avoid_W = {Eigen::Vector3d::Zero(), Eigen::Vector3d(3.5, 0.0, 0.0)};
  const StartStance st = findStartStance(s, wall, o);
  ASSERT_TRUE(st.found()) << st.reason;
  for (const Eigen::Vector3d& a : o.avoid_W) {
    EXPECT_GE(std::hypot(st.shift_W.x() - a.x(), st.shift_W.z() - a.z()), o.avoid_radius_m);
  }
  EXPECT_NEAR(st.shift_W.x(), -3.0, 1e-9);  // nearest in x to the layout, on the free side
  EXPECT_NEAR(st.shift_W.z(), -0.5, 1e-9);  // the foot: the lowest row of sites
}

TEST(StartStance, ABoundedSearchSaysWhatStopsIt) {
  // The same rock, but the layout may move only 1 m: no place within it.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 8.0, 0.0, 4.0, 0.05, {{-2.0, 3.0, -1.0, 2.0}});
  StartSearch search;
  search.shift_max_m = 1.0;
  const StartStance st = findStartStance(s, wall, search);
  EXPECT_FALSE(st.found());
  EXPECT_THAT(st.reason, HasSubstr("has no usable grip site within 0.35 m"));
  EXPECT_THAT(st.reason, HasSubstr("moved up to 1 m"));
}

TEST(StartStance, AnOverloadedGripSaysByHowMuch) {
  // Six robots in a chain of 1.4 m tethers put on the paper's two-row numbering: robot 2
  // (bottom right) is tied across the 2.12 m diagonal to robot 3, 0.72 m beyond the rest length
  // at 100 N/m. No move of the whole layout slackens it.
  Scenario s = defaultScenario();
  s.body = *dynamics::findBody("moon");
  s.tethers.topology = formation::TetherTopology::kChain;
  s.tethers.rest_length = 1.4;
  s.formation.robots = 6;
  s.formation.positions = formation::FormationParams::defaultPositions(6);
  s.resolve();
  const test::MaskedWall wall(-1.0, 6.0, -0.5, 4.0, 0.05, {});
  StartSearch search;
  search.shift_max_m = 0.5;
  const StartStance st = findStartStance(s, wall, search);
  ASSERT_FALSE(st.found());
  EXPECT_THAT(st.reason, HasSubstr("grip is overloaded in equilibrium: its load of"));
  EXPECT_THAT(st.reason, HasSubstr("% of what it holds"));
  // Left to the planner's own layout, the same formation stands.
  s.formation.positions.clear();
  s.resolve();
  EXPECT_TRUE(findStartStance(s, wall).found());
}

TEST(StartStance, OptionsOutOfRangeNameTheField) {
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 6.0, -0.5, 4.0, 0.05, {});
  StartSearch bad;
  bad.shift_max_m = -1.0;
  try {
    (void)findStartStance(s, wall, bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "plan.start_search_radius_m");
  }
}

}  // namespace
}  // namespace cliffhop::planner
