#include "cliffhop/formation/formation_tethers.hpp"

#include <gtest/gtest.h>

#include "cliffhop/formation/tether_statics.hpp"

namespace cliffhop::formation {
namespace {

TetherParams soft() {
  TetherParams p;
  p.rest_length = 1.5;
  p.stiffness = 30.0;
  p.damping = 3.0;
  p.max_length = 3.0;
  return p;
}

std::vector<Eigen::Vector3d> paperX() {
  return {{1.5, 0.15, 1.5}, {1.5, 0.15, 0.0}, {0.0, 0.15, 1.5}, {0.0, 0.15, 0.0}};
}

TEST(FormationTethers, SlackAtTheStance) {
  FormationTethers f(TetherNetwork(soft(), paperX()));
  for (const auto& F : f.state().on_robot) EXPECT_EQ(F.norm(), 0.0);
  for (double t : f.state().tension) EXPECT_EQ(t, 0.0);
}

TEST(FormationTethers, TheHubBalancesAndMatchesTheStatics) {
  const TetherNetwork net(soft(), paperX());
  FormationTethers f(net);
  // Robot 1 hangs where the statics put it, the others at their stance.
  const StaticsSolution st = solveStatics(net, 0b1110, 3.0, 3.71);
  ASSERT_EQ(st.status, StaticsStatus::kConverged);
  std::vector<Eigen::Vector3d> p = paperX();
  p[0] = st.nodes[1];
  const std::vector<Eigen::Vector3d> v(4, Eigen::Vector3d::Zero());
  const auto& s = f.evaluate(p, v);
  EXPECT_LT((s.hub - st.nodes[0]).norm(), 1e-8);
  // The massless hub passes the pulls on: they sum to zero.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& F : s.on_robot) sum += F;
  EXPECT_LT(sum.norm(), 1e-8);
  // The hanging robot's tether holds its weight.
  EXPECT_NEAR(s.on_robot[0].z(), 3.0 * 3.71, 1e-6);
  for (std::size_t e = 0; e < s.tension.size(); ++e)
    EXPECT_NEAR(s.tension[e], st.tensions[e], 1e-6);
}

TEST(FormationTethers, DampersSeeTheHubMove) {
  const TetherNetwork net(soft(), paperX());
  FormationTethers f(net);
  std::vector<Eigen::Vector3d> p = paperX();
  p[0].z() += 2.0;  // robot 1 pulls its tether taut
  std::vector<Eigen::Vector3d> v(4, Eigen::Vector3d::Zero());
  const double still = f.evaluate(p, v).tension[0];
  v[0] = Eigen::Vector3d(0, 0, 1);  // moving away: the damper adds to the tension
  const double moving = f.evaluate(p, v).tension[0];
  EXPECT_GT(moving, still);
  EXPECT_GT(f.state().hub_velocity.z(), 0.0);
}

}  // namespace
}  // namespace cliffhop::formation
