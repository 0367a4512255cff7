#include "cliffhop/formation/tether_params.hpp"

#include <gtest/gtest.h>

namespace cliffhop::formation {
namespace {

using Edges = std::vector<std::array<int, 2>>;

TEST(TetherEdges, StarChainRing) {
  TetherParams t;
  EXPECT_EQ(resolveTetherEdges(t, 4), (Edges{{0, 1}, {0, 2}, {0, 3}, {0, 4}}));
  EXPECT_TRUE(usesHub(t, 4));
  t.topology = TetherTopology::kChain;
  EXPECT_EQ(resolveTetherEdges(t, 3), (Edges{{1, 2}, {2, 3}}));
  EXPECT_FALSE(usesHub(t, 3));
  t.topology = TetherTopology::kRing;
  EXPECT_EQ(resolveTetherEdges(t, 3), (Edges{{1, 2}, {2, 3}, {3, 1}}));
  EXPECT_EQ(resolveTetherEdges(t, 2), (Edges{{1, 2}}));  // a ring of two is one tether
}

TEST(TetherEdges, ExplicitListIsChecked) {
  TetherParams t;
  t.topology = TetherTopology::kEdges;
  t.edges = {{1, 2}, {2, 3}};
  EXPECT_EQ(resolveTetherEdges(t, 3), t.edges);

  auto message = [&](Edges e, int robots) {
    t.edges = std::move(e);
    try {
      (void)resolveTetherEdges(t, robots);
    } catch (const InputError& err) {
      EXPECT_EQ(err.key(), "edges");
      return std::string(err.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{1, 5}}, 3).find("names node 5"), std::string::npos);
  EXPECT_NE(message({{2, 2}}, 3).find("joins a node to itself"), std::string::npos);
  EXPECT_NE(message({{1, 2}, {2, 1}, {2, 3}}, 3).find("listed twice"), std::string::npos);
  EXPECT_NE(message({{1, 2}}, 3).find("robot 3 unconnected"), std::string::npos);
}

TEST(TetherParams, ValidateLengthsAndEdgeUse) {
  TetherParams t;
  EXPECT_NO_THROW(t.validate());
  t.max_length = 0.5;
  EXPECT_THROW(t.validate(), InputError);
  t = TetherParams{};
  t.edges = {{1, 2}};
  EXPECT_THROW(t.validate(), InputError);  // edges given but topology is star
}

}  // namespace
}  // namespace cliffhop::formation
