#include "cliffhop/planner/exact_hop.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "cliffhop/formation/tether_params.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"

namespace cliffhop::planner {
namespace {

using V = Eigen::Vector3d;

formation::TetherParams tethers(formation::TetherTopology topology) {
  formation::TetherParams t;
  t.topology = topology;
  t.rest_length = 1.4;
  t.max_length = 3.0;
  return t;
}

TEST(TautAlongFlights, AFlightThatStretchesItsTetherIsFoundWhereItNeedsTheMostLength) {
  // Two robots in a chain: robot 2 grips at the origin, robot 1 flies from 0.5 m beside it.
  const auto chain = tethers(formation::TetherTopology::kChain);
  const std::vector<V> centres{V(0.5, 0, 0), V::Zero()};
  const std::vector<int> movers{0};
  // Straight out to 1.3 m: within the rest length all the way.
  const std::vector<std::vector<V>> straight{{V(0.5, 0, 0), V(0.9, 0, 0), V(1.3, 0, 0)}};
  EXPECT_FALSE(tautAlongFlights(chain, centres, movers, straight, 0.1, 1.4));
  // To the same place bowed out of the wall by 0.9 m: 1.5 m from robot 2 at its second point.
  const std::vector<std::vector<V>> bowed{
      {V(0.5, 0, 0), V(0.9, 0.9, 0), V(1.2, 0.9, 0), V(1.3, 0, 0)}};
  const auto taut = tautAlongFlights(chain, centres, movers, bowed, 0.1, 1.4);
  ASSERT_TRUE(taut);
  EXPECT_EQ(taut->robot, 0);
  EXPECT_NEAR(taut->span, 1.5, 1e-12);
  EXPECT_NEAR(taut->time, 0.2, 1e-12);
  // With 0.1 m more reach it is slack.
  EXPECT_FALSE(tautAlongFlights(chain, centres, movers, bowed, 0.1, 1.5));
}

TEST(TautAlongFlights, ATetherBetweenTwoGrippingRobotsIsNotLookedAt) {
  // Robots 2 and 3 grip 2 m apart (their tether taut, which the stance's statics hold); robot 1
  // flies by robot 2 on a slack tether.
  const auto chain = tethers(formation::TetherTopology::kChain);
  const std::vector<V> centres{V(0, 0, 0.5), V::Zero(), V(2.0, 0, 0)};
  const std::vector<int> movers{0};
  const std::vector<std::vector<V>> path{{V(0, 0, 0.5), V(0.3, 0, 1.0), V(0, 0, 1.2)}};
  EXPECT_FALSE(tautAlongFlights(chain, centres, movers, path, 0.1, 1.4));
}

TEST(TautAlongFlights, ARobotTiedToTheHubMustFitInTheHubsBallWithTheOthers) {
  // A star of three: robots 1 and 2 grip 1 m apart, robot 3 flies from above their midpoint
  // (the three on a circle of 0.625 m) to 2 m beyond robot 2, where the smallest ball round
  // the three (on a line from x = -0.5 to 2.5) has a radius of 1.5 m.
  const auto star = tethers(formation::TetherTopology::kStar);
  const std::vector<V> centres{V(-0.5, 0, 0), V(0.5, 0, 0), V(0, 0, 1)};
  const std::vector<int> movers{2};
  const std::vector<std::vector<V>> near{{V(0, 0, 1)}};
  EXPECT_FALSE(tautAlongFlights(star, centres, movers, near, 0.1, 1.4));
  const std::vector<std::vector<V>> away{{V(0, 0, 1), V(2.5, 0, 0)}};
  const auto taut = tautAlongFlights(star, centres, movers, away, 0.1, 1.4);
  ASSERT_TRUE(taut);
  EXPECT_EQ(taut->robot, 2);
  EXPECT_NEAR(taut->span, 1.5, 1e-9);
  EXPECT_NEAR(taut->time, 0.1, 1e-12);
}

TEST(TethersHeldSlack, AChainHoldsAFlyingRobotByItsGrippingNeighboursOnly) {
  // A chain of three: robot 2 flies between robots 1 and 3, both gripping.
  const auto chain = tethers(formation::TetherTopology::kChain);
  const std::vector<V> centres{V(-1, 0, 0), V(0, 0, 0.5), V(1, 0, 0)};
  const std::vector<hop::TetherReach> middle =
      tethersHeldSlack(chain, centres, std::vector<int>{1}, 1, 1.4);
  ASSERT_EQ(middle.size(), 2u);
  EXPECT_EQ(middle[0].anchor_W, centres[0]);
  EXPECT_EQ(middle[1].anchor_W, centres[2]);
  EXPECT_EQ(middle[0].length_m, 1.4);
  // Robot 1 hops with robot 2: robot 2 holds nothing it can count on, robot 3 holds robot 2.
  const std::vector<int> both{0, 1};
  EXPECT_TRUE(tethersHeldSlack(chain, centres, both, 0, 1.4).empty());
  const std::vector<hop::TetherReach> second = tethersHeldSlack(chain, centres, both, 1, 1.4);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].anchor_W, centres[2]);
}

TEST(TethersHeldSlack, AStarHoldsAFlyingRobotByTheHubsBallAndWithinItTheFlightIsSlack) {
  // Four robots in a star, robot 4 flying: the hub can stay at the centre of the smallest ball
  // round robots 1-3. Every place within reach of it is one tautAlongFlights lets robot 4 be.
  const auto star = tethers(formation::TetherTopology::kStar);
  const std::vector<V> centres{V(0, 0, 0), V(1.5, 0, 0), V(0, 0, 1.5), V(1.5, 0, 1.5)};
  const std::vector<int> movers{3};
  const std::vector<hop::TetherReach> held = tethersHeldSlack(star, centres, movers, 3, 1.4);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_NEAR((held[0].anchor_W - V(0.75, 0, 0.75)).norm(), 0.0, 1e-9);
  std::srand(3);
  int inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const V p = held[0].anchor_W + 1.6 * V::Random();
    const bool within = (p - held[0].anchor_W).norm() <= held[0].length_m;
    const std::vector<std::vector<V>> path{{centres[3], p}};
    if (within) {
      ++inside;
      EXPECT_FALSE(tautAlongFlights(star, centres, movers, path, 0.1, 1.4)) << p.transpose();
    }
  }
  EXPECT_GT(inside, 500);
  // Robot 4 alone on the hub: no gripping robot holds it.
  const std::vector<V> two{V(0, 0, 0), V(1, 0, 0)};
  const auto pair = tethers(formation::TetherTopology::kStar);
  EXPECT_EQ(tethersHeldSlack(pair, two, std::vector<int>{0, 1}, 0, 1.4).size(), 0u);
}

TEST(TautAlongFlights, RobotsFlyingTogetherAreTakenWhereEachIsAtTheSameTime) {
  // Two robots in a chain both fly, apart. Each alone, the other where it took off, keeps the
  // tether slack (1.3 m and 0.8 m); together they are 1.6 m apart after 0.2 s. A path that has
  // ended holds its last point.
  const auto chain = tethers(formation::TetherTopology::kChain);
  const std::vector<V> centres{V::Zero(), V(0.5, 0, 0)};
  const std::vector<std::vector<V>> first{{V::Zero(), V(-0.8, 0, 0)}};
  const std::vector<std::vector<V>> second{{V(0.5, 0, 0), V(0.6, 0, 0), V(0.8, 0, 0)}};
  EXPECT_FALSE(tautAlongFlights(chain, centres, std::vector<int>{0}, first, 0.1, 1.4));
  EXPECT_FALSE(tautAlongFlights(chain, centres, std::vector<int>{1}, second, 0.1, 1.4));
  const std::vector<std::vector<V>> both{first[0], second[0]};
  const auto taut = tautAlongFlights(chain, centres, std::vector<int>{0, 1}, both, 0.1, 1.4);
  ASSERT_TRUE(taut);
  EXPECT_NEAR(taut->span, 1.6, 1e-12);
  EXPECT_NEAR(taut->time, 0.2, 1e-12);
}

TEST(SolveExactHop, TheFlownPathRunsFromTakeOffToTheGuidedLandingEveryInterval) {
  // The default robot on Mars hops 1.2 m up the flat wall: flown guided, it lands within a
  // few millimetres of its site, on a path sampled every kFlownPathInterval s.
  const Scenario s = defaultScenario();
  const FlatWallSites wall(-1.0, 1.0, 0.0, 3.0, 0.05, formation::GripCapacity::isotropic(45, 0.1));
  const auto from = wall.nearestUsable(V(0, 0, 0.5), 0.01);
  const auto to = wall.nearestUsable(V(0.2, 0, 1.7), 0.01);
  ASSERT_TRUE(from && to);
  std::string why;
  std::vector<V> path;
  const auto hop = solveExactHop(s, wall, 0, *from, *to, s.robot.mass, 0.0, why, nullptr, &path);
  ASSERT_TRUE(hop) << why;
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(static_cast<double>(path.size()), hop->duration / kFlownPathInterval + 1.0, 1.0);
  EXPECT_LT((path.front() - hop->from_W).norm(), 1e-9);
  EXPECT_LT((path.back() - hop->to_W).norm(), 0.005);
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_LT((path[i] - path[i - 1]).norm(), 4.0 * kFlownPathInterval) << i;  // < 4 m/s
    EXPECT_NEAR(path[i].y(), s.robot.radius(), 0.01) << i;  // along the wall, off it
  }
  // Without a flown path asked for, the same hop.
  const auto plain = solveExactHop(s, wall, 0, *from, *to, s.robot.mass, 0.0, why);
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->thrust.size(), hop->thrust.size());
}

}  // namespace
}  // namespace cliffhop::planner
