#include "cliffhop/formation/tether_network.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::formation {
namespace {

using ::testing::HasSubstr;
using P = std::vector<Eigen::Vector3d>;

TetherParams tethers(TetherTopology topology) {
  TetherParams t;
  t.topology = topology;
  t.stiffness = 200.0;
  t.damping = 5.0;
  t.rest_length = 1.0;
  t.max_length = 2.5;
  return t;
}

TEST(TetherNetwork, TensionOnlySpringDamper) {
  const TetherNetwork net(tethers(TetherTopology::kChain), P{{0, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(net.tension(0.5), 0.0);        // slack
  EXPECT_EQ(net.tension(1.0), 0.0);        // exactly at rest length: slack
  EXPECT_EQ(net.tension(0.9, 10.0), 0.0);  // no damping while slack
  EXPECT_NEAR(net.tension(1.1), 200.0 * 0.1, 1e-12);
  EXPECT_NEAR(net.tension(1.1, 2.0), 200.0 * 0.1 + 5.0 * 2.0, 1e-12);
  EXPECT_EQ(net.tension(1.1, -10.0), 0.0);  // a tether cannot push
}

TEST(TetherNetwork, NodesEdgesAndHub) {
  const P square{{1.5, 0, 1.5}, {1.5, 0, 0}, {0, 0, 1.5}, {0, 0, 0}};
  const TetherNetwork star(tethers(TetherTopology::kStar), square);
  EXPECT_TRUE(star.hasHub());
  EXPECT_EQ(star.robots(), 4);
  EXPECT_EQ(star.nodes(), 5);
  EXPECT_EQ(star.edges().size(), 4u);
  const auto nodes = star.stanceNodes();
  EXPECT_TRUE(nodes[0].isApprox(Eigen::Vector3d(0.75, 0, 0.75)));
  EXPECT_TRUE(nodes[3].isApprox(square[2]));
  const TetherNetwork chain(tethers(TetherTopology::kChain), square);
  EXPECT_FALSE(chain.hasHub());
  EXPECT_EQ(chain.edges().size(), 3u);
}

TEST(TetherNetwork, NodeForcesAreEqualAndOppositeAlongTheTether) {
  const P square{{1.5, 0, 1.5}, {1.5, 0, 0}, {0, 0, 1.5}, {0, 0, 0}};
  const TetherNetwork star(tethers(TetherTopology::kStar), square);
  const auto nodes = star.stanceNodes();
  const auto f = star.nodeForces(nodes);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& x : f) sum += x;
  EXPECT_LT(sum.norm(), 1e-12);
  const double stretch = std::sqrt(2.0) * 0.75 - 1.0;
  EXPECT_NEAR(f[1].norm(), 200.0 * stretch, 1e-12);
  EXPECT_LT(f[0].norm(), 1e-12);  // the centre of a square: balanced
  EXPECT_TRUE(f[1].normalized().isApprox(Eigen::Vector3d(-1, 0, -1).normalized()));
  // Damping while taut, from the rate of lengthening.
  std::vector<Eigen::Vector3d> v(nodes.size(), Eigen::Vector3d::Zero());
  v[1] = Eigen::Vector3d(1, 0, 1) / std::sqrt(2.0);  // robot 1 moving away from the hub at 1 m/s
  const TetherForce t = star.tether(0, nodes, v);
  EXPECT_TRUE(t.taut);
  EXPECT_NEAR(t.tension, 200.0 * stretch + 5.0 * 1.0, 1e-12);
}

TEST(TetherNetwork, StanceBeyondMaxLengthIsInvalid) {
  try {
    const TetherNetwork net(tethers(TetherTopology::kChain), P{{0, 0, 0}, {3, 0, 0}});
    ADD_FAILURE() << "over-stretched stance accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "positions_m");
    EXPECT_THAT(e.what(), HasSubstr("robots 1 and 2 3 m apart"));
    EXPECT_THAT(e.what(), HasSubstr("max_length_m (2.5 m)"));
  }
  const TetherNetwork net(tethers(TetherTopology::kChain), P{{0, 0, 0}, {2, 0, 0}});
  std::vector<Eigen::Vector3d> nodes = net.stanceNodes();
  EXPECT_TRUE(net.overStretched(nodes).empty());
  nodes[2].x() = 2.6;
  EXPECT_EQ(net.overStretched(nodes), std::vector<std::size_t>{0});
}

TEST(TetherNetwork, ACandidateStanceBeyondMaxLengthIsAnOutcome) {
  const StanceNetwork far =
      TetherNetwork::atStance(tethers(TetherTopology::kChain), P{{0, 0, 0}, {1, 0, 0}, {4, 0, 0}});
  EXPECT_FALSE(far.network);
  ASSERT_TRUE(far.stretched);
  EXPECT_EQ(far.stretched->a, 2);
  EXPECT_EQ(far.stretched->b, 3);
  EXPECT_DOUBLE_EQ(far.stretched->length, 3.0);
  EXPECT_EQ(far.stretched->describe(),
            "put robots 2 and 3 3 m apart, stretching their tether beyond max_length_m (2.5 m)");
  const StanceNetwork near =
      TetherNetwork::atStance(tethers(TetherTopology::kChain), P{{0, 0, 0}, {2, 0, 0}});
  EXPECT_FALSE(near.stretched);
  ASSERT_TRUE(near.network);
  EXPECT_EQ(near.network->edges().size(), 1u);
  // A hub's tethers are the statics' to stretch, not the stance's.
  EXPECT_TRUE(
      TetherNetwork::atStance(tethers(TetherTopology::kStar), P{{0, 0, 0}, {4, 0, 0}}).network);
  // Bad input is still an error.
  EXPECT_THROW((void)TetherNetwork::atStance(tethers(TetherTopology::kStar), P{}), InputError);
}

TEST(TetherNetwork, BadInputNamesTheField) {
  EXPECT_THROW(TetherNetwork(tethers(TetherTopology::kStar), P{}), InputError);
  EXPECT_THROW(TetherNetwork(tethers(TetherTopology::kStar), P{{0, 0, NAN}}), InputError);
  TetherParams t = tethers(TetherTopology::kStar);
  t.max_length = 0.5;
  try {
    const TetherNetwork net(t, P{{0, 0, 0}, {1, 0, 0}});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "max_length_m");
  }
}

TEST(RobotMask, BitsRangesAndMembership) {
  EXPECT_EQ(robotBit(0), RobotMask{0b1});
  EXPECT_EQ(robotBit(3), RobotMask{0b1000});
  EXPECT_EQ(allRobots(4), RobotMask{0b1111});
  EXPECT_EQ(allRobots(32), ~RobotMask{0});
  EXPECT_EQ(robotRange(1, 3), RobotMask{0b0110});
  EXPECT_EQ(robotRange(0, 4), allRobots(4));
  EXPECT_EQ(robotRange(2, 2), RobotMask{0});
  EXPECT_EQ(robotRange(3, 1), RobotMask{0});
  EXPECT_TRUE(contains(robotRange(1, 3), 2));
  EXPECT_FALSE(contains(robotRange(1, 3), 3));
}

}  // namespace
}  // namespace cliffhop::formation
