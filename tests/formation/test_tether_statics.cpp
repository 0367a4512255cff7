#include "cliffhop/formation/tether_statics.hpp"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::formation {
namespace {

using P = std::vector<Eigen::Vector3d>;
constexpr double kMass = 3.0;
constexpr double kG = 3.71;
constexpr double kW = kMass * kG;

TetherParams tethers(TetherTopology topology, double damping = 5.0) {
  TetherParams t;
  t.topology = topology;
  t.stiffness = 200.0;
  t.damping = damping;
  t.rest_length = 1.0;
  t.max_length = 2.5;
  return t;
}

/// Largest net force on a free node, recomputed from the network: gravity on hanging robots,
/// none on the hub.
double balance(const TetherNetwork& net, const StaticsSolution& s) {
  const auto f = net.nodeForces(s.nodes);
  double worst = 0.0;
  if (net.hasHub()) worst = f[0].norm();
  for (int r = 0; r < net.robots(); ++r) {
    if (contains(s.anchored, r)) continue;
    worst =
        std::max(worst, (f[static_cast<std::size_t>(r + 1)] + Eigen::Vector3d(0, 0, -kW)).norm());
  }
  return worst;
}

TEST(GripCapacity, IsotropicAndHookModels) {
  const GripCapacity iso = GripCapacity::isotropic(20.0, 0.1);
  EXPECT_DOUBLE_EQ(iso.pull_off, 2.0);
  EXPECT_DOUBLE_EQ(iso.utilisation({0, 0, -10}), 0.5);
  EXPECT_DOUBLE_EQ(iso.utilisation({10, 0, 0}), 0.5);  // sideways: any direction along the wall
  EXPECT_DOUBLE_EQ(iso.utilisation({0, 1, -10}), 0.5 + 0.5);
  EXPECT_DOUBLE_EQ(iso.utilisation({0, -5, -10}), 0.5);  // a push into the wall is free
  EXPECT_EQ(iso.utilisation({0, 0, 0}), 0.0);
  // Homogeneous: the equivalent shear load is the utilisation of the unit grip.
  const GripCapacity unit = GripCapacity::isotropic(1.0, 0.1);
  const Eigen::Vector3d f(3, 0.4, -7);
  EXPECT_NEAR(iso.utilisation(f), unit.utilisation(f) / 20.0, 1e-15);
  EXPECT_EQ(iso.holds(f), unit.utilisation(f) <= 20.0);
}

TEST(TetherStatics, OneRobotHangingFromOneAnchor) {
  // Robot 2 anchored at the origin; robot 1, above it, fails and hangs on one tether.
  const TetherNetwork net(tethers(TetherTopology::kChain), P{{0, 0, 1.2}, {0, 0, 0}});
  const StaticsSolution s = solveStatics(net, 0b10, kMass, kG);
  ASSERT_EQ(s.status, StaticsStatus::kConverged) << toString(s.status);
  EXPECT_NEAR(s.nodes[1].z(), -(1.0 + kW / 200.0), 1e-12);  // extension m g / k
  EXPECT_NEAR(s.nodes[1].x(), 0.0, 1e-12);
  EXPECT_NEAR(s.tensions[0], kW, 1e-9);
  EXPECT_TRUE(s.wall_forces[1].isApprox(Eigen::Vector3d(0, 0, -2.0 * kW), 1e-12));
  EXPECT_TRUE(s.contact_forces[1].isApprox(Eigen::Vector3d(0, 0, 2.0 * kW), 1e-12));
  EXPECT_EQ(s.wall_forces[0], Eigen::Vector3d::Zero());
  EXPECT_LE(s.residual, 1e-9);
  EXPECT_LE(balance(net, s), 1e-9);
}

TEST(TetherStatics, HubBetweenSymmetricAnchors) {
  // Robots 1 and 2 anchored at (+-1.5, 0, 0), the hub of a star between them.
  TetherParams t = tethers(TetherTopology::kEdges);
  t.edges = {{0, 1}, {0, 2}};
  const TetherNetwork two(t, P{{1.5, 0, 0}, {-1.5, 0, 0}});
  const StaticsSolution s = solveStatics(two, 0b11, kMass, kG);
  ASSERT_EQ(s.status, StaticsStatus::kConverged);
  EXPECT_LT(s.nodes[0].norm(), 1e-12);
  EXPECT_NEAR(s.tensions[0], 200.0 * 0.5, 1e-9);
  EXPECT_TRUE(s.wall_forces[0].isApprox(Eigen::Vector3d(-100.0, 0, -kW), 1e-12));

  // Robot 3 hangs from the hub: the hub sinks to z = -h where 2 k (l - L0) h / l = m g,
  // l = sqrt(1.5^2 + h^2); robot 3 hangs L0 + m g / k below it.
  t.edges = {{0, 1}, {0, 2}, {0, 3}};
  const TetherNetwork three(t, P{{1.5, 0, 0}, {-1.5, 0, 0}, {0, 0, 1.0}});
  const StaticsSolution h = solveStatics(three, 0b011, kMass, kG);
  ASSERT_EQ(h.status, StaticsStatus::kConverged) << toString(h.status);
  double lo = 0.0;
  double hi = 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double l = std::hypot(1.5, mid);
    (2.0 * 200.0 * (l - 1.0) * mid / l < kW ? lo : hi) = mid;
  }
  EXPECT_NEAR(h.nodes[0].z(), -lo, 1e-10);
  EXPECT_NEAR(h.nodes[0].x(), 0.0, 1e-10);
  EXPECT_NEAR(h.nodes[3].z(), -lo - 1.0 - kW / 200.0, 1e-10);
  EXPECT_NEAR(h.tensions[2], kW, 1e-9);
  // Each anchor carries its weight plus half the hanging robot's, and the pull inwards.
  EXPECT_NEAR(h.wall_forces[0].z(), -kW - 0.5 * kW, 1e-9);
  EXPECT_NEAR(h.wall_forces[0].x(), -h.wall_forces[1].x(), 1e-9);
  EXPECT_LE(balance(three, h), 1e-9);
}

TEST(TetherStatics, SlackTethersCarryNothing) {
  // Anchors 1 m apart: the hub at their midpoint has both tethers slack (0.5 m < 1 m).
  const TetherNetwork net(tethers(TetherTopology::kStar), P{{0.5, 0, 0}, {-0.5, 0, 0}});
  const StaticsSolution s = solveStatics(net, 0b11, kMass, kG);
  ASSERT_EQ(s.status, StaticsStatus::kConverged);
  EXPECT_EQ(s.tensions[0], 0.0);
  EXPECT_EQ(s.tensions[1], 0.0);
  EXPECT_TRUE(s.wall_forces[0].isApprox(Eigen::Vector3d(0, 0, -kW)));
  // A robot 0.6 m below an anchor on a slack chain tether: hangs until it is taut.
  const TetherNetwork chain(tethers(TetherTopology::kChain), P{{0, 0, 0}, {0, 0, -0.6}});
  const StaticsSolution c = solveStatics(chain, 0b01, kMass, kG);
  ASSERT_EQ(c.status, StaticsStatus::kConverged);
  EXPECT_NEAR(c.nodes[2].z(), -(1.0 + kW / 200.0), 1e-12);
}

TEST(TetherStatics, ResidualsOfTheSixRobotStar) {
  const P six{{3, 0, 1.5}, {3, 0, 0}, {1.5, 0, 1.5}, {1.5, 0, 0}, {0, 0, 1.5}, {0, 0, 0}};
  TetherParams t = tethers(TetherTopology::kStar);
  t.rest_length = 1.7;  // the corners are 1.68 m from the centroid
  t.max_length = 4.0;
  const TetherNetwork net(t, six);
  for (RobotMask failing :
       {RobotMask{0b000001}, RobotMask{0b100001}, RobotMask{0b001100}, RobotMask{0b011110}}) {
    const StaticsSolution s = solveStatics(net, allRobots(6) & ~failing, kMass, kG);
    ASSERT_EQ(s.status, StaticsStatus::kConverged) << failing;
    EXPECT_LE(balance(net, s), 1e-9) << failing;
    EXPECT_LT(s.iterations, 60) << failing;
    // The anchors together hold the whole formation's weight (the hub is massless).
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (const auto& f : s.wall_forces) total += f;
    EXPECT_NEAR(total.z(), -6.0 * kW, 1e-8) << failing;
    EXPECT_NEAR(total.x(), 0.0, 1e-8) << failing;
  }
}

TEST(TetherStatics, EquilibriumBeyondMaxLengthIsReported) {
  TetherParams t = tethers(TetherTopology::kChain);
  t.stiffness = 5.0;  // m g / k = 2.2 m of stretch: beyond max_length 2.5 m
  const TetherNetwork net(t, P{{0, 0, 0}, {0, 0, -0.6}});
  const StaticsSolution s = solveStatics(net, 0b01, kMass, kG);
  EXPECT_EQ(s.status, StaticsStatus::kOverStretched);
  EXPECT_EQ(s.over_stretched, std::vector<std::size_t>{0});
}

TEST(TetherStatics, NoAnchorsAndBadInput) {
  const TetherNetwork net(tethers(TetherTopology::kChain), P{{0, 0, 0}, {0, 0, -0.6}});
  EXPECT_EQ(solveStatics(net, 0, kMass, kG).status, StaticsStatus::kNoAnchors);
  try {
    (void)solveStatics(net, 1, -3.0, kG);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "robot.mass_kg");
  }
  EXPECT_THROW((void)solveStatics(net, 1, kMass, NAN), InputError);
}

TEST(TetherCascade, ReleasesAnchorsInOrder) {
  // A vertical chain, tethers just slack at the stance: robot 3 fails and hangs from robot 2
  // (load 2 m g), which lets go; then robots 2 and 3 hang from robot 1 (load 3 m g).
  const TetherNetwork net(tethers(TetherTopology::kChain), P{{0, 0, 2}, {0, 0, 1}, {0, 0, 0}});
  std::vector<GripCapacity> grips{GripCapacity::isotropic(2.5 * kW, 0.1),
                                  GripCapacity::isotropic(1.5 * kW, 0.1),
                                  GripCapacity::isotropic(1.0 * kW, 0.1)};
  const CascadeResult falls = solveCascade(net, 0b100, grips, kMass, kG);
  EXPECT_EQ(falls.status, CascadeStatus::kFalls) << toString(falls.status);
  EXPECT_EQ(falls.release_order, (std::vector<int>{2, 1}));
  EXPECT_EQ(falls.released, (std::vector<RobotMask>{0b010, 0b001}));

  grips[0] = GripCapacity::isotropic(3.5 * kW, 0.1);
  const CascadeResult holds = solveCascade(net, 0b100, grips, kMass, kG);
  EXPECT_EQ(holds.status, CascadeStatus::kStable);
  EXPECT_EQ(holds.release_order, (std::vector<int>{2}));
  EXPECT_NEAR(holds.utilisation[0], 3.0 / 3.5, 1e-9);
  EXPECT_EQ(holds.final_state.anchored, RobotMask{0b001});
  EXPECT_NEAR(holds.final_state.nodes[3].z(), 2.0 - 2.0 * (1.0 + 1.5 * kW / 200.0), 1e-9);

  EXPECT_THROW((void)solveCascade(net, 0b100, std::span(grips).first(2), kMass, kG), InputError);
}

TEST(TetherCascade, HooksCannotHoldTheXsSidewaysPull) {
  // The paper's X on Mars with the default tethers (rest 1 m, the corners 1.06 m from the
  // hub): every anchor is pulled towards the hub, outside a hook's friction cone of 0.15.
  const P square{{1.5, 0, 1.5}, {1.5, 0, 0}, {0, 0, 1.5}, {0, 0, 0}};
  const TetherNetwork net(tethers(TetherTopology::kStar), square);
  const std::vector<GripCapacity> hooks(4, GripCapacity{1000.0, 100.0, 0.15});
  const CascadeResult c = solveCascade(net, 0b0001, hooks, kMass, kG);
  ASSERT_FALSE(c.released.empty());
  // The first round: robots 2 and 3, pulled along the wall towards the sinking hub.
  EXPECT_EQ(c.released.front(), RobotMask{0b0110});
  const std::vector<GripCapacity> spheres(4, GripCapacity::isotropic(1000.0, 0.1));
  EXPECT_EQ(solveCascade(net, 0b0001, spheres, kMass, kG).status, CascadeStatus::kStable);
}

}  // namespace
}  // namespace cliffhop::formation
