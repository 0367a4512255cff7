#include "cliffhop/formation/formation_params.hpp"

#include <gtest/gtest.h>

#include "cliffhop/core/enclosing_ball.hpp"
#include "cliffhop/core/error.hpp"

namespace cliffhop::formation {
namespace {

TEST(Formation, DefaultIsThePapersSquare) {
  const auto p = FormationParams::defaultPositions(4);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], Eigen::Vector3d(1.5, 0, 1.5));
  EXPECT_EQ(p[1], Eigen::Vector3d(1.5, 0, 0));
  EXPECT_EQ(p[2], Eigen::Vector3d(0, 0, 1.5));
  EXPECT_EQ(p[3], Eigen::Vector3d(0, 0, 0));
}

TEST(Formation, OddCountsFillTopFirst) {
  const auto p = FormationParams::defaultPositions(3);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], Eigen::Vector3d(1.5, 0, 1.5));
  EXPECT_EQ(p[2], Eigen::Vector3d(0, 0, 1.5));
}

TEST(Formation, ResolveFillsAndChecks) {
  FormationParams f;
  f.robots = 6;
  f.resolve(0.3, TetherParams{});
  EXPECT_EQ(f.positions.size(), 6u);

  f.robots = 5;  // positions now list 6
  EXPECT_THROW(f.resolve(0.3, TetherParams{}), InputError);

  f.robots = 2;
  f.positions = {{0, 0, 0}, {0.1, 0, 0}};
  try {
    f.resolve(0.3, TetherParams{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

// The longest tether of a layout, measured on the positions themselves: the distance between
// two tied robots, the radius of the smallest ball round the robots tied to the hub.
double longestTether(const std::vector<Eigen::Vector3d>& p, const TetherParams& t) {
  double longest = 0.0;
  std::vector<Eigen::Vector3d> hub;
  for (const auto& e : resolveTetherEdges(t, static_cast<int>(p.size()))) {
    if (e[0] == 0) {
      hub.push_back(p[static_cast<std::size_t>(e[1] - 1)]);
    } else {
      longest = std::max(
          longest,
          (p[static_cast<std::size_t>(e[0] - 1)] - p[static_cast<std::size_t>(e[1] - 1)]).norm());
    }
  }
  if (!hub.empty()) longest = std::max(longest, enclosingBall(hub).radius);
  return longest;
}

TEST(Formation, TheLayoutStartsEveryTopologySlack) {
  // Every formation of 2 to 8 robots, on every topology, with the default tethers and with
  // the shorter tethers of the chain and ring examples: no tether longer than its rest length,
  // no two robots closer than two diameters.
  for (const double rest : {1.75, 1.4}) {
    for (const TetherTopology topology :
         {TetherTopology::kStar, TetherTopology::kChain, TetherTopology::kRing}) {
      for (int n = 2; n <= 8; ++n) {
        TetherParams t;
        t.rest_length = rest;
        t.topology = topology;
        const auto p = FormationParams::layoutFor(n, t, 0.3);
        ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
        EXPECT_LE(longestTether(p, t), 0.9 * rest + 1e-9)
            << choiceName(kTetherTopologyNames, topology) << " of " << n << ", rest " << rest;
        for (std::size_t a = 0; a < p.size(); ++a) {
          for (std::size_t b = a + 1; b < p.size(); ++b) EXPECT_GE((p[a] - p[b]).norm(), 0.6);
        }
      }
    }
  }
}

TEST(Formation, TheLayoutKeepsThePapersSquareForItsStar) {
  // The paper's four on a star of the default tethers: its numbering and its 1.5 m square.
  EXPECT_EQ(FormationParams::layoutFor(4, TetherParams{}, 0.3),
            FormationParams::defaultPositions(4));
}

TEST(Formation, AChainSnakesAlongTheRows) {
  // The paper's numbering ties robot 2 (bottom right) to robot 3 (top of the next column) across
  // a diagonal of 2.12 m; a chain of 1.4 m tethers is renumbered so that each link is one step of
  // the grid, shrunk to 0.9 x 1.4 = 1.26 m.
  TetherParams t;
  t.topology = TetherTopology::kChain;
  t.rest_length = 1.4;
  const auto p = FormationParams::layoutFor(6, t, 0.3);
  for (std::size_t k = 0; k + 1 < p.size(); ++k) EXPECT_NEAR((p[k + 1] - p[k]).norm(), 1.26, 1e-9);
}

TEST(Formation, AnExplicitNetworkIsLaidOutToo) {
  // The Ceres example's network: the hub ties robots 2 and 4; 1-3, 1-2 and 3-4 are direct.
  TetherParams t;
  t.topology = TetherTopology::kEdges;
  t.edges = {{0, 2}, {0, 4}, {1, 3}, {1, 2}, {3, 4}};
  EXPECT_LE(longestTether(FormationParams::layoutFor(4, t, 0.3), t), 0.9 * t.rest_length + 1e-9);
}

}  // namespace
}  // namespace cliffhop::formation
