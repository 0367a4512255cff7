#include "cliffhop/analysis/tether_load_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <utility>

#include "cliffhop/core/error.hpp"
#include "cliffhop/formation/tether_catch.hpp"
#include "cliffhop/formation/tether_statics.hpp"

namespace cliffhop::analysis {
namespace {

// The stiff, pretensioned X of examples/mars-4-taut-x.yaml: 1 m tethers, 200 N/m.
planner::Scenario tautX() {
  planner::Scenario s = planner::defaultScenario();
  s.tethers.stiffness = 200.0;
  s.tethers.damping = 5.0;
  s.tethers.rest_length = 1.0;
  s.tethers.max_length = 2.5;
  return s;
}

using ::testing::HasSubstr;

constexpr double kW = 3.0 * 3.71;  // the paper's robot on Mars [N]

TEST(TetherLoadModel, TwoRobotsHoldTwoWeightsLikeTheSharedModel) {
  // The default grid of 2: robot 1 at (0,0,1.5) above robot 2 at the origin, the hub between
  // them and both tethers slack (0.75 m < 1 m). Whichever fails hangs below the other.
  const planner::Scenario s = planner::defaultScenario();
  const TetherLoadModel m(TetherLoadModel::Kind::kStatic, s);
  EXPECT_EQ(m.name(), "tethered");
  for (formation::RobotMask f : {formation::RobotMask{0b01}, formation::RobotMask{0b10}}) {
    const auto loads = m.anchorLoads(2, f);
    ASSERT_EQ(loads.size(), 1u);
    EXPECT_NEAR(loads[0], 2.0 * kW, 1e-9) << f;
  }
}

TEST(TetherLoadModel, DynamicPeakOfTwoRobotsIsTheSnatchLoad) {
  // A chain of two: robot 1, 1.5 m above robot 2, its tether already stretched s0 = 0.5 m,
  // falls past robot 2 to L0 + x below it. Undamped, energy balance:
  // k x^2 / 2 = k s0^2 / 2 + m g (1.5 + L0 + x).
  planner::Scenario s = tautX();
  s.tethers.topology = formation::TetherTopology::kChain;
  s.tethers.damping = 0.0;
  const TetherLoadModel m(TetherLoadModel::Kind::kDynamic, s);
  EXPECT_EQ(m.name(), "dynamic");
  const double k = s.tethers.stiffness;
  const double c = 0.5 * k * 0.25 + kW * 2.5;
  const double x = (kW + std::sqrt(kW * kW + 2.0 * k * c)) / k;
  const auto loads = m.anchorLoads(2, 0b01);
  ASSERT_EQ(loads.size(), 1u);
  EXPECT_NEAR(loads[0], k * x + kW, 1e-5 * k * x);
  const auto statics = TetherLoadModel(TetherLoadModel::Kind::kStatic, s).anchorLoads(2, 0b01);
  EXPECT_NEAR(statics[0], 2.0 * kW, 1e-9);
  EXPECT_GT(loads[0], 7.0 * statics[0]);
}

TEST(TetherLoadModel, MonteCarloOfTheStaticsHasTheSharedCriticalCountForTwoRobots) {
  // Fixed spine capacities of 1.5 N: the anchor holds 2 m g = 22.26 N from S = 15 spines on.
  const planner::Scenario s = planner::defaultScenario();
  const TetherLoadModel m(TetherLoadModel::Kind::kStatic, s);
  MonteCarloOptions o;
  o.robots = {2};
  o.failing = {1};
  o.spines = {14, 15};
  o.trials = 1000;
  o.threads = 1;
  o.capacity = CapacityDistribution::fixed(1.5);
  const MonteCarloResult r = runMonteCarlo(o, m);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].p_fail, 1.0);
  EXPECT_EQ(r.rows[1].p_fail, 0.0);
  EXPECT_EQ(r.model, "tethered");
}

TEST(TetherLoadModel, AnchorsOfTheXCarryUnequalLoads) {
  // The paper's four: robot 1 (top right) fails; the anchors' loads differ (the shared model
  // would give each 4 m g / 3), and the total is at least the formation's weight.
  const planner::Scenario s = planner::defaultScenario();
  const TetherLoadModel m(TetherLoadModel::Kind::kStatic, s);
  const auto loads = m.anchorLoads(4, 0b0001);
  ASSERT_EQ(loads.size(), 3u);
  double total = 0.0;
  for (double x : loads) total += x;
  EXPECT_GE(total, 4.0 * kW - 1e-9);
  EXPECT_GT(*std::max_element(loads.begin(), loads.end()), 4.0 * kW / 3.0);
  // The dynamic peaks exceed the static loads.
  const TetherLoadModel d(TetherLoadModel::Kind::kDynamic, s);
  const auto peaks = d.anchorLoads(4, 0b0001);
  ASSERT_EQ(peaks.size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) EXPECT_GE(peaks[a], loads[a] - 1e-6) << a;
  EXPECT_GT(peaks[0] + peaks[1] + peaks[2], 1.2 * total);
}

// The numbers docs/formation-failure.md quotes ("Why they differ": unequal sharing and snatch;
// "Modelling choices": hub), at the defaults (Mars, 3 kg, star, 1.75 m, 100 N/m, 5 N s/m, 3 m
// stop), to 0.1 N. A default that moves them fails here: correct the doc with what this test
// prints (build/release/tests/test_planner
// --gtest_filter=TetherLoadModel.TheLoadsFormationFailureMdQuotes).
TEST(TetherLoadModel, TheLoadsFormationFailureMdQuotes) {
  constexpr double kDocTol = 0.1;  // N
  const planner::Scenario s = planner::defaultScenario();
  const double m = s.robot.mass;
  const double g = s.body.surface_gravity;
  const TetherLoadModel statics(TetherLoadModel::Kind::kStatic, s);
  const TetherLoadModel dynamic(TetherLoadModel::Kind::kDynamic, s);

  // Unequal sharing: the paper's X, robot 1 (top right) fails; the anchors are robots 2
  // (bottom right), 3 (top left) and 4 (bottom left), in that order. The hub hangs straight
  // below robot 3, whose tether alone is taut: robot 3 holds its weight and robot 1's, the
  // others their own.
  const auto x = statics.anchorLoads(4, 0b0001);
  ASSERT_EQ(x.size(), 3u);
  EXPECT_NEAR(x[0], 11.1, kDocTol);
  EXPECT_NEAR(x[1], 22.3, kDocTol);
  EXPECT_NEAR(x[2], 11.1, kDocTol);
  EXPECT_NEAR(4.0 * kW / 3.0, 14.8, kDocTol);  // the shared model's share
  const formation::StaticsSolution eq = formation::solveStatics(statics.network(4), 0b1110, m, g);
  ASSERT_EQ(eq.status, formation::StaticsStatus::kConverged);
  const Eigen::Vector3d hub = eq.nodes[0];
  EXPECT_NEAR(hub.x(), 0.0, 1e-6);  // robot 3 is at x = 0, z = 1.5
  EXPECT_LT(hub.z(), 0.0);
  std::cout << "X, robot 1 failing: anchors 2, 3, 4 hold " << x[0] << ", " << x[1] << ", " << x[2]
            << " N; hub at (" << hub.x() << ", " << hub.z() << ") m\n";

  // Snatch: two robots of the default grid, robot 1 falls past robot 2 until the two tethers
  // in series catch it.
  const auto two_static = statics.anchorLoads(2, 0b01);
  const auto two_peak = dynamic.anchorLoads(2, 0b01);
  ASSERT_EQ(two_peak.size(), 1u);
  EXPECT_NEAR(two_static[0], 22.3, kDocTol);
  EXPECT_NEAR(two_peak[0], 86.5, kDocTol);
  std::cout << "two robots, robot 1 failing: anchor " << two_static[0] << " N at rest, "
            << two_peak[0] << " N at the peak of the catch\n";

  // Hub: undamped, the light hub's peak converges slowly to the massless hub's, the closed form
  // of one mass dropped 1.5 m + 2 rest lengths onto the two tethers in series (k / 2); the
  // anchor holds that tension and its own weight.
  planner::Scenario undamped = s;
  undamped.tethers.damping = 0.0;
  const TetherLoadModel u(TetherLoadModel::Kind::kDynamic, undamped);
  const double w = m * g;
  const double h = 1.5 + 2.0 * s.tethers.rest_length;
  const double massless = w + w + std::sqrt(w * w + 2.0 * w * h * s.tethers.stiffness / 2.0);
  EXPECT_NEAR(massless, 97.7, kDocTol);
  double previous = std::numeric_limits<double>::infinity();
  for (const auto& [fraction, doc] : {std::pair{1e-3, 111.4}, std::pair{1e-5, 102.4}}) {
    formation::CatchOptions o;
    o.hub_mass_fraction = fraction;
    const formation::CatchResult r = formation::simulateCatch(u.network(2), 0b01, m, g, o);
    ASSERT_EQ(r.status, formation::CatchStatus::kCaught);
    EXPECT_NEAR(r.peak_load[1], doc, kDocTol) << "hub fraction " << fraction;
    EXPECT_LT(r.peak_load[1], previous);
    EXPECT_GT(r.peak_load[1], massless);
    previous = r.peak_load[1];
    std::cout << "undamped, hub of " << fraction << " robot: anchor peak " << r.peak_load[1]
              << " N (massless hub: " << massless << " N)\n";
  }
}

TEST(TetherLoadModel, HooksCannotHoldSidewaysPulls) {
  planner::Scenario s = tautX();  // pretension pulls every anchor sideways towards the hub
  TetherLoadOptions o;
  o.grip = GripDirections::kHooks;
  const TetherLoadModel m(TetherLoadModel::Kind::kStatic, s, o);
  EXPECT_EQ(m.unitGrip().cone, s.microspines.friction.lo);
  const auto loads = m.anchorLoads(4, 0b0001);
  EXPECT_TRUE(std::any_of(loads.begin(), loads.end(), [](double x) { return std::isinf(x); }));
  // Straight down, hooks and spheres agree.
  const TetherLoadModel iso(TetherLoadModel::Kind::kStatic, s);
  EXPECT_NEAR(m.anchorLoads(2, 0b01)[0], iso.anchorLoads(2, 0b01)[0], 1e-12);
}

TEST(TetherLoadModel, FormationsWithoutAValidNetworkAreInputErrors) {
  planner::Scenario s = planner::defaultScenario();
  s.tethers.topology = formation::TetherTopology::kRing;  // the default grid of 6: 3.35 m tether
  const TetherLoadModel ring(TetherLoadModel::Kind::kStatic, s);
  EXPECT_EQ(ring.anchorLoads(4, 0b0001).size(), 3u);
  try {
    (void)ring.anchorLoads(6, 0b000001);
    ADD_FAILURE() << "over-stretched ring accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "robots");
    EXPECT_THAT(e.what(), HasSubstr("no tether network of 6 robots"));
    EXPECT_THAT(e.what(), HasSubstr("beyond max_length_m"));
  }
  s.tethers.topology = formation::TetherTopology::kEdges;
  s.tethers.edges = {{0, 1}, {0, 2}, {0, 3}, {0, 4}};
  const TetherLoadModel edges(TetherLoadModel::Kind::kStatic, s);
  EXPECT_EQ(edges.anchorLoads(4, 0b0001).size(), 3u);
  EXPECT_THROW((void)edges.anchorLoads(3, 0b001), InputError);  // node 4 of 3 robots
  EXPECT_THROW((void)makeTetherLoadModel("shared", s), InputError);
  s.robot.mass = 0.0;
  EXPECT_THROW(TetherLoadModel(TetherLoadModel::Kind::kStatic, s), InputError);
}

TEST(TetherLoadModel, OverStretchedEquilibriumIsAFall) {
  planner::Scenario s = planner::defaultScenario();
  s.tethers.stiffness = 4.0;  // 2 m g / k = 5.6 m of stretch
  const TetherLoadModel m(TetherLoadModel::Kind::kStatic, s);
  const auto loads = m.anchorLoads(2, 0b01);
  ASSERT_EQ(loads.size(), 1u);
  EXPECT_EQ(loads[0], std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace cliffhop::analysis
