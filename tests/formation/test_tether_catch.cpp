#include "cliffhop/formation/tether_catch.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"

namespace cliffhop::formation {
namespace {

using P = std::vector<Eigen::Vector3d>;
constexpr double kMass = 3.0;
constexpr double kG = 3.71;
constexpr double kW = kMass * kG;
constexpr double kK = 200.0;

TetherParams tethers(TetherTopology topology, double damping) {
  TetherParams t;
  t.topology = topology;
  t.stiffness = kK;
  t.damping = damping;
  t.rest_length = 1.0;
  t.max_length = 2.5;
  return t;
}

/// Peak tension of a mass m dropped a height h onto an undamped linear tether of stiffness k.
double snatch(double h) { return kW + std::sqrt(kW * kW + 2.0 * kW * h * kK); }

/// The error the integrator may leave in the peak tension: k times the position error, which
/// is at most about one local tolerance (abs_tol + rel_tol |x|, |x| <= 2 m) per accepted step,
/// with a safety factor of 10 for the error estimate being an estimate.
double tolerance(const CatchResult& r, const CatchOptions& o) {
  const double per_step = o.integrator.abs_tol + o.integrator.rel_tol * 2.0;
  return 10.0 * kK * per_step * static_cast<double>(r.steps);
}

TEST(TetherCatch, OneMassOnALinearSpringMatchesTheClosedForm) {
  // Robot 2 anchored at the origin; robot 1 starts 0.4 m below it, its tether slack, and
  // falls h = L0 - 0.4 = 0.6 m before the tether goes taut. No damping.
  for (const double start : {-0.4, -1.0, 0.5}) {  // h = 0.6, 0 (taut at once), 1.5
    const double h = 1.0 + start;
    const TetherNetwork net(tethers(TetherTopology::kChain, 0.0), P{{0, 0, start}, {0, 0, 0}});
    CatchOptions o;
    o.duration = std::sqrt(2.0 * h / kG) + 2.0 * kPi * std::sqrt(kMass / kK);  // one period
    const CatchResult r = simulateCatch(net, 0b01, kMass, kG, o);
    ASSERT_EQ(r.status, CatchStatus::kCaught) << toString(r.status);
    const double expected = snatch(h);
    const double tol = tolerance(r, o);
    EXPECT_LT(tol, 1e-5 * expected);  // the bound is tight enough to mean something
    // The anchor holds its own weight and the tether's pull, both down.
    EXPECT_NEAR(r.peak_load[1], expected + kW, tol) << "h = " << h;
    EXPECT_NEAR(r.peak_wall_force[1].z(), -(expected + kW), tol);
    EXPECT_NEAR(r.peak_tension[0], expected, 1e-3 * expected);  // sampled, not refined
    if (h > 0.0) {
      EXPECT_NEAR(r.taut_time, std::sqrt(2.0 * h / kG), 1e-9);
    }
    // Where the velocity of y(tau) = (g / w^2)(1 - cos w tau) + (v0 / w) sin w tau vanishes.
    EXPECT_NEAR(r.peak_time[1],
                std::sqrt(2.0 * h / kG) +
                    (kPi - std::atan(std::sqrt(2.0 * kG * h) * std::sqrt(kK / kMass) / kG)) /
                        std::sqrt(kK / kMass),
                1e-6);
    // The static load is m g + m g; the dynamic peak exceeds it, at least twice the weight.
    EXPECT_NEAR(r.static_load[1], 2.0 * kW, 1e-9);
    EXPECT_GT(r.peak_load[1], r.static_load[1] + kW - 1e-6);
    EXPECT_EQ(r.peak_load[0], 0.0);
  }
}

TEST(TetherCatch, DampedCatchSettlesToTheStatics) {
  // A hub between two anchors and robot 3 falling straight down under it (no swing, which the
  // tethers' axial dampers would not damp).
  TetherParams t = tethers(TetherTopology::kStar, 20.0);
  const TetherNetwork net(t, P{{0, 0, 1.0}, {1.5, 0, 0}, {-1.5, 0, 0}});
  CatchOptions o;
  o.duration = 40.0;
  o.integrator.rel_tol = 1e-8;
  o.integrator.abs_tol = 1e-10;
  const CatchResult r = simulateCatch(net, 0b0001, kMass, kG, o);
  ASSERT_EQ(r.status, CatchStatus::kCaught) << toString(r.status);
  const StaticsSolution s = solveStatics(net, 0b1110, kMass, kG);
  EXPECT_LT((r.final_nodes[1] - s.nodes[1]).norm(), 1e-4);
  EXPECT_LT((r.final_nodes[0] - s.nodes[0]).norm(), 1e-4);
  for (std::size_t a = 1; a < 3; ++a) {
    EXPECT_GT(r.peak_load[a], 1.05 * r.static_load[a]) << "anchor " << a + 1;
    EXPECT_NEAR(r.static_load[a], s.wall_forces[a].norm(), 1e-9);
  }
}

TEST(TetherCatch, TheLightHubStandsInForTheMasslessOne) {
  // The paper's X, robot 1 fails: the peak loads converge as the hub's mass goes to zero.
  const P square{{1.5, 0, 1.5}, {1.5, 0, 0}, {0, 0, 1.5}, {0, 0, 0}};
  const TetherNetwork net(tethers(TetherTopology::kStar, 5.0), square);
  CatchOptions o;
  o.duration = 3.0;
  const CatchResult coarse = simulateCatch(net, 0b0001, kMass, kG, o);
  o.hub_mass_fraction = 1e-4;
  const CatchResult fine = simulateCatch(net, 0b0001, kMass, kG, o);
  ASSERT_EQ(coarse.status, CatchStatus::kCaught);
  ASSERT_EQ(fine.status, CatchStatus::kCaught);
  double excess = 0.0;
  for (std::size_t a = 1; a < 4; ++a) {
    EXPECT_NEAR(coarse.peak_load[a], fine.peak_load[a], 5e-3 * fine.peak_load[a]) << a;
    EXPECT_GE(fine.peak_load[a], fine.static_load[a] - 1e-9) << a;
    excess = std::max(excess, fine.peak_load[a] / fine.static_load[a]);
  }
  EXPECT_GT(excess, 1.2);
}

TEST(TetherCatch, ATetherAtItsStopEndsTheCatch) {
  TetherParams t = tethers(TetherTopology::kChain, 0.0);
  t.stiffness = 20.0;  // a soft tether: the drop of 1.5 m stretches it past 2.5 m
  const TetherNetwork net(t, P{{0, 0, 0.5}, {0, 0, 0}});
  const CatchResult r = simulateCatch(net, 0b01, kMass, kG);
  EXPECT_EQ(r.status, CatchStatus::kTetherAtStop);
}

TEST(TetherCatch, BadOptionsNameTheField) {
  const TetherNetwork net(tethers(TetherTopology::kChain, 0.0), P{{0, 0, 0.5}, {0, 0, 0}});
  CatchOptions o;
  o.hub_mass_fraction = 0.0;
  try {
    (void)simulateCatch(net, 0b01, kMass, kG, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "hub_mass_fraction");
  }
  EXPECT_EQ(simulateCatch(net, 0b11, kMass, kG).status, CatchStatus::kNoAnchors);
}

}  // namespace
}  // namespace cliffhop::formation
