#include "cliffhop/analysis/gait_optimizer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"

namespace cliffhop::analysis {
namespace {

using ::testing::AnyOf;
using ::testing::Contains;
using ::testing::HasSubstr;

GaitOptions massAware(GaitOptions g) {
  g.accounting = PropellantAccounting::kMassAware;
  return g;
}

// The paper's robot on Mars: 3 kg, 15.99 N, 340.2 s.
constexpr double kM = 3.0, kT = 15.99, kIsp = 340.2, kG = 3.71;

TEST(GaitPhysics, PropellantPerMetreFallsAsTheInverseSquareRootOfTheRise) {
  // The closed form (mass falling during the burn) against the constant-mass derivation
  // m_p / d = (m / c) sqrt(2 g / d) sqrt(n / (n - 1)).
  double prev = std::numeric_limits<double>::infinity();
  for (double d : {0.25, 0.5, 1.0, 1.27, 2.0, 3.0, 4.0}) {
    const double exact = hop::burnCoastForRise(kM, kT, kIsp, kG, d)->propellant / d;
    const double est = burnCoastPropellantPerMetre(kM, kT, kIsp, kG, d);
    EXPECT_LT(exact, prev) << d;  // longer hops are cheaper per metre
    prev = exact;
    // The burnt mass (a fraction ~ m_p / m) only helps, and only at that order.
    const double burnt = exact * d / kM;
    EXPECT_LT(exact, est) << d;
    EXPECT_LT(est / exact - 1.0, burnt) << d;
    // Doubling the rise cuts the cost per metre by sqrt(2), a little more with the mass loss.
    const double twice = hop::burnCoastForRise(kM, kT, kIsp, kG, 2.0 * d)->propellant / d / 2;
    const double slope = std::log(twice / exact) / std::log(2.0);
    EXPECT_NEAR(slope, -0.5, 2.0 * burnt) << d;
    EXPECT_LT(slope, -0.5) << d;
  }
  // The gravity loss sqrt(n / (n - 1)): per metre, less thrust costs more.
  for (double throttle : {0.75, 0.8, 0.9}) {
    const double full = hop::burnCoastForRise(kM, kT, kIsp, kG, 1.27)->propellant;
    const double part = hop::burnCoastForRise(kM, throttle * kT, kIsp, kG, 1.27)->propellant;
    const double n = kT / (kM * kG), nt = throttle * n;
    EXPECT_GT(part, full);
    EXPECT_NEAR(part / full, std::sqrt(nt / (nt - 1.0) / (n / (n - 1.0))), 0.01 * part / full)
        << throttle;
  }
  EXPECT_TRUE(std::isinf(burnCoastPropellantPerMetre(kM, 0.5 * kT, kIsp, kG, 1.0)));
}

TEST(GaitPhysics, TheClimbLastsAsLongAsThePropellantWhateverTheHop) {
  // A burn-coast hop flies t_b + v_b / g = (Isp g0 / g) ln(m_before / m_after): the flight
  // times of a robot's hops telescope to (Isp g0 / g) ln(m0 / m_final), whatever the rise and
  // the throttle; each group of hoppers takes its turn.
  const planner::Scenario s = planner::defaultScenario();
  const double c = kIsp * kStandardGravity;
  for (double rise : {0.4, 1.27, 2.5}) {
    for (double throttle : {0.8, 1.0}) {
      for (int k : {1, 2}) {
        GaitOptions g;
        g.hop_rise = rise;
        g.throttle = throttle;
        g.hop_at_once = k;
        const ClimbBudget b = fixedGaitBudget(s, 1.0, massAware(g));
        ASSERT_TRUE(b.feasible);
        const double groups = k == 1 ? 4.0 : 2.0;
        EXPECT_NEAR(b.time, groups * (c / kG) * std::log(3.0 / b.final_mass), 1e-6 * b.time)
            << rise << " " << throttle << " " << k;
      }
    }
  }
}

TEST(GaitBudget, FractionalHopsAreContinuousWhereTheWholeHopsJump) {
  // Find a rise where one more millimetre loses a whole hop; the continuous count does not jump.
  const planner::Scenario s = planner::defaultScenario();
  GaitOptions g = massAware(GaitOptions{});
  double a = 1.27, b = 1.40;
  g.hop_rise = a;
  const int h = fixedGaitBudget(s, 1.0, g).hops_per_robot;
  for (int i = 0; i < 60; ++i) {
    g.hop_rise = 0.5 * (a + b);
    (fixedGaitBudget(s, 1.0, g).hops_per_robot == h ? a : b) = g.hop_rise;
  }
  g.hop_rise = a;
  const ClimbBudget below = fixedGaitBudget(s, 1.0, g);
  g.hop_rise = b;
  const ClimbBudget above = fixedGaitBudget(s, 1.0, g);
  EXPECT_EQ(below.hops_per_robot, h);
  EXPECT_EQ(above.hops_per_robot, h - 1);
  EXPECT_NEAR(below.fractionalHops(), above.fractionalHops(), 1e-6);
  EXPECT_NEAR(above.next_hop_propellant, above.last_hop_propellant, 1e-4);
}

TEST(GaitOptimizer, ThePapersGaitIsValidAndTheOptimumClimbsFarther) {
  const GaitOptimum r = optimiseGait(planner::defaultScenario(), 1.0);
  ASSERT_TRUE(r.feasible) << r.reason;
  EXPECT_TRUE(r.baseline_round.valid) << r.baseline_round.reason;
  EXPECT_NEAR(r.baseline.climb,
              fixedGaitBudget(planner::defaultScenario(), 1.0, massAware(GaitOptions{})).climb,
              1e-12);
  EXPECT_GE(r.best.budget.climb, r.baseline.climb);
  EXPECT_GT(r.gain_fraction, 0.2);  // the longest valid hop is well beyond 1.27 m
  EXPECT_NEAR(r.gain, r.best.budget.climb - r.baseline.climb, 1e-9);
  // Full thrust, the longest hop the stances allow.
  EXPECT_DOUBLE_EQ(r.best.gait.throttle, 1.0);
  EXPECT_THAT(r.best.binding, Contains(GaitLimit::kThrustLimit));
  EXPECT_THAT(r.best.binding, Contains(r.best.bound.limit));
  EXPECT_NEAR(r.best.gait.hop_rise, r.best.bound.rise_max, 0.05 * r.best.bound.rise_max);
  ASSERT_EQ(r.per_gait.size(), 3u);
  for (const GaitChoice& c : r.per_gait) {
    ASSERT_TRUE(c.budget.feasible) << c.budget.reason;
    EXPECT_TRUE(c.round.valid);
    EXPECT_GE(c.round.contingency_margin, 1.0);
    EXPECT_LE(c.budget.climb, r.best.budget.climb);
    EXPECT_GT(c.nlopt_status, 0);
  }
  // Climb grows about as the square root of the rise (the cost per metre as its inverse).
  EXPECT_NEAR(r.best.budget.climb / r.baseline.climb,
              std::sqrt(r.best.gait.hop_rise / GaitOptions{}.hop_rise), 0.02);
}

TEST(GaitOptimizer, NoPointOfABruteForceScanClimbsHigher) {
  const planner::Scenario s = planner::defaultScenario();
  const GaitOptimum r = optimiseGait(s, 1.0);
  ASSERT_TRUE(r.feasible);
  const double lift = 3.0 * kG / kT;
  for (const GaitChoice& c : r.per_gait) {
    ASSERT_TRUE(c.budget.feasible);
    const double d_max = c.bound.rise_max;
    double best = 0.0;
    GaitOptions g = c.gait;
    // Coarse over the whole box of rise and throttle ...
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; j <= 6; ++j) {
        g.hop_rise = 0.05 + (d_max - 0.05) * i / 40.0;
        g.throttle = 1.01 * lift + (1.0 - 1.01 * lift) * j / 6.0;
        best = std::max(best, fixedGaitBudget(s, 1.0, g).climb);
      }
    }
    // ... and fine at full thrust near the bound, where the whole-hop saw-tooth is.
    g.throttle = 1.0;
    for (int i = 0; i <= 400; ++i) {
      g.hop_rise = d_max - 0.1 * i / 400.0;
      best = std::max(best, fixedGaitBudget(s, 1.0, g).climb);
    }
    EXPECT_LE(best, c.budget.climb * (1.0 + 1e-9)) << "hop_at_once " << c.gait.hop_at_once;
    // And the optimum is no better than its own box allows: it is one of its points.
    EXPECT_LE(c.gait.hop_rise, d_max);
    EXPECT_GT(best, 0.99 * c.budget.climb);
  }
}

TEST(GaitOptimizer, TheRiseBoundIsWhereTheStancesFail) {
  const planner::Scenario s = planner::defaultScenario();
  const GaitSearchOptions o;
  for (int k = 1; k <= 3; ++k) {
    const RiseBound b = riseBound(s, 3.0, k, o);
    ASSERT_GT(b.rise_max, 1.27) << k;
    EXPECT_TRUE(checkGaitRound(s, 3.0, b.rise_max, k, o).valid);
    const RoundVerdict beyond = checkGaitRound(s, 3.0, b.rise_max + 2.0 * o.rise_tol, k, o);
    EXPECT_FALSE(beyond.valid);
    EXPECT_EQ(beyond.limit, b.limit);
    EXPECT_NE(b.limit, GaitLimit::kNone);
    EXPECT_NE(b.limit, GaitLimit::kRiseCap);
    // No longer valid hop hides beyond the bound, up to twice the tethers' stop.
    for (double d = b.rise_max + 0.01; d <= 2.0 * s.tethers.max_length; d += 0.05) {
      EXPECT_FALSE(checkGaitRound(s, 3.0, d, k, o).valid) << k << " " << d;
    }
    // Without the slip the stances at rest allow at least as much.
    EXPECT_GE(b.rise_max_at_rest, b.rise_max - o.rise_tol);
    EXPECT_TRUE(checkGaitRound(s, 3.0, b.rise_max_at_rest, k, o, false).valid);
  }
}

TEST(GaitOptimizer, TheLimitIsTheOneTheStanceCodeSays) {
  const planner::Scenario paper = planner::defaultScenario();
  GaitSearchOptions o;
  for (int k = 1; k <= 3; ++k) {
    const RiseBound b = riseBound(paper, 3.0, k, o);
    EXPECT_NE(b.code, planner::StanceCode::kValid) << k;
    EXPECT_EQ(b.limit, limitOf(b.code)) << k << " " << b.reason;
    EXPECT_EQ(b.limit_at_rest, limitOf(b.code_at_rest)) << k;
    const RoundVerdict beyond = checkGaitRound(paper, 3.0, b.rise_max + 2.0 * o.rise_tol, k, o);
    EXPECT_EQ(beyond.limit, limitOf(beyond.code)) << k;
  }

  // Weak grips: a robot that slips pulls an anchor off.
  GaitSearchOptions weak;
  weak.wall_spines = 20.0;
  const RiseBound w = riseBound(paper, 3.0, 1, weak);
  EXPECT_EQ(w.code, planner::StanceCode::kContingencyAnchorOverloaded) << w.reason;
  EXPECT_EQ(w.limit, GaitLimit::kContingency);

  // Grips that hold anything, robots chained: robot 1 hops 1.5 m above robot 2 and their 3 m
  // tether stops it.
  planner::Scenario chained = paper;
  chained.tethers.topology = formation::TetherTopology::kChain;
  GaitSearchOptions strong;
  strong.wall_spines = 1000.0;
  const RiseBound c = riseBound(chained, 3.0, 1, strong);
  EXPECT_EQ(c.code, planner::StanceCode::kTetherOverStretched) << c.reason;
  EXPECT_EQ(c.limit, GaitLimit::kTetherReach);
  EXPECT_NEAR(c.rise_max, 1.5, strong.rise_tol);
  EXPECT_THAT(c.reason, HasSubstr("stretching their tether beyond max_length_m"));

  // The margin asked for is no stance code: the stances are valid, the contingency limits.
  GaitSearchOptions careful;
  careful.contingency_margin_min = 100.0;
  const RoundVerdict m = checkGaitRound(paper, 3.0, 1.0, 1, careful);
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.code, planner::StanceCode::kValid);
  EXPECT_EQ(m.limit, GaitLimit::kContingency);
}

TEST(GaitOptimizer, EveryStanceCodeHasItsLimit) {
  using planner::StanceCode;
  EXPECT_EQ(limitOf(StanceCode::kValid), GaitLimit::kNone);
  EXPECT_EQ(limitOf(StanceCode::kTetherOverStretched), GaitLimit::kTetherReach);
  EXPECT_EQ(limitOf(StanceCode::kEquilibriumOverStretched), GaitLimit::kTetherReach);
  EXPECT_EQ(limitOf(StanceCode::kAnchorOverloaded), GaitLimit::kAnchorGrip);
  for (StanceCode c : {StanceCode::kContingencyAnchorOverloaded,
                       StanceCode::kContingencyOverStretched, StanceCode::kContingencyNoEquilibrium,
                       StanceCode::kCatchFailed, StanceCode::kCatchAnchorOverloaded}) {
    EXPECT_EQ(limitOf(c), GaitLimit::kContingency) << planner::toString(c);
  }
  EXPECT_EQ(limitOf(StanceCode::kRobotsOverlap), GaitLimit::kOverlap);
  EXPECT_EQ(limitOf(StanceCode::kStaticsFailed), GaitLimit::kStatics);
  EXPECT_EQ(limitOf(StanceCode::kUnusableSite), GaitLimit::kStatics);
}

TEST(GaitOptimizer, TheFixedGaitPlannerAgreesOnTheBound) {
  // The planner of the paper's gait (its own stance sequence on a 1 cm grid of sites, every hop
  // solved by Ipopt) climbs at a centimetre below the bound and is stopped a centimetre beyond.
  const planner::Scenario s = planner::defaultScenario();
  const RiseBound b = riseBound(s, 3.0, 1, GaitSearchOptions{});
  const planner::FlatWallSites sites(
      -0.2, 1.7, -0.2, 9.0, 0.01,
      formation::GripCapacity::isotropic(30.0 * s.microspines.capacity_mean,
                                         s.microspines.pull_off_fraction));
  planner::FixedGaitOptions o;
  o.hop_rise = std::floor(b.rise_max * 100.0) / 100.0 - 0.01;
  const planner::PlanResult ok = planner::planFixedGait(s, sites, 2.0 * o.hop_rise, o);
  EXPECT_TRUE(ok.solved()) << ok.reason;
  o.hop_rise = std::ceil(b.rise_max * 100.0) / 100.0 + 0.01;
  const planner::PlanResult stuck = planner::planFixedGait(s, sites, 2.0 * o.hop_rise, o);
  EXPECT_FALSE(stuck.solved());
  // A centimetre beyond, the slip and the taut tethers' pull at rest both fail (riseBound
  // reports whichever fails at the bound itself; the planner meets the one its order checks
  // first).
  EXPECT_THAT(stuck.reason, AnyOf(HasSubstr("contingency"), HasSubstr("grip is overloaded")));
  EXPECT_LT(b.rise_max_at_rest, o.hop_rise);
}

TEST(GaitOptimizer, WeakerGripsOrAStifferMarginShortenTheHops) {
  const planner::Scenario s = planner::defaultScenario();
  const GaitOptimum base = optimiseGait(s, 1.0);
  GaitSearchOptions weak;
  weak.wall_spines = 20.0;  // 30 N: one anchor can no longer hold the other three
  const GaitOptimum w = optimiseGait(s, 1.0, {}, weak);
  ASSERT_TRUE(w.feasible);
  EXPECT_EQ(w.best.gait.hop_at_once, 1);
  EXPECT_LT(w.best.gait.hop_rise, base.best.gait.hop_rise);
  EXPECT_EQ(w.best.bound.limit, GaitLimit::kContingency);
  EXPECT_FALSE(w.per_gait[2].budget.feasible);
  EXPECT_EQ(w.per_gait[2].bound.limit, GaitLimit::kContingency);
  EXPECT_GE(w.best.budget.climb, w.baseline.climb);

  GaitSearchOptions careful;
  careful.contingency_margin_min = 1.5;
  const GaitOptimum c = optimiseGait(s, 1.0, {}, careful);
  ASSERT_TRUE(c.feasible);
  for (const GaitChoice& g : c.per_gait) {
    if (g.budget.feasible) {
      EXPECT_GE(g.round.contingency_margin, 1.5);
    }
  }
  EXPECT_LE(c.best.budget.climb, base.best.budget.climb);
}

TEST(GaitOptimizer, ASingleValidRiseLeavesNLoptOnlyTheThrottle) {
  // A scan step past the bound and a tolerance wider than it: the rise bound is rise_min itself,
  // and NLopt optimises the throttle alone (from the given 0.8 up to full thrust).
  GaitSearchOptions o;
  o.rise_min = 2.25;
  o.rise_step = 0.1;
  o.rise_tol = 0.2;
  o.hop_at_once_max = 1;
  GaitOptions given;
  given.throttle = 0.8;
  const GaitOptimum r = optimiseGait(planner::defaultScenario(), 1.0, given, o);
  ASSERT_TRUE(r.feasible) << r.reason;
  ASSERT_EQ(r.per_gait.size(), 1u);
  EXPECT_DOUBLE_EQ(r.best.bound.rise_max, 2.25);
  EXPECT_DOUBLE_EQ(r.best.gait.hop_rise, 2.25);
  EXPECT_DOUBLE_EQ(r.best.gait.throttle, 1.0);
  EXPECT_GT(r.best.nlopt_status, 0);
  EXPECT_GT(r.best.evaluations, 2);
}

TEST(GaitOptimizer, NeverWorseThanAValidGivenGait) {
  const planner::Scenario s = planner::defaultScenario();
  for (double propellant : {0.05, 0.3, 1.0}) {
    for (int k : {1, 2}) {
      GaitOptions given;
      given.hop_at_once = k;
      given.hop_rise = 1.0;
      given.dwell = 0.5;
      const GaitOptimum r = optimiseGait(s, propellant, given);
      ASSERT_TRUE(r.feasible && r.baseline_round.valid);
      EXPECT_GE(r.best.budget.climb, r.baseline.climb) << propellant << " " << k;
      EXPECT_DOUBLE_EQ(r.best.gait.dwell, 0.5);  // the dwell is kept
    }
  }
}

TEST(GaitOptimizer, SaysWhyNoGaitClimbs) {
  planner::Scenario s = planner::defaultScenario();
  s.robot.thruster.thrust_max = 10.0;  // less than the 11.1 N weight
  const GaitOptimum weak = optimiseGait(s, 1.0);
  EXPECT_FALSE(weak.feasible);
  EXPECT_THAT(weak.reason, HasSubstr("thrust-to-weight"));

  GaitSearchOptions dyn;
  dyn.dynamic_catch = true;  // 30-spine grips do not hold the snatch of the paper's X
  dyn.rise_step = 0.5;
  const GaitOptimum r = optimiseGait(planner::defaultScenario(), 1.0, {}, dyn);
  EXPECT_FALSE(r.feasible);
  EXPECT_THAT(r.reason, HasSubstr("dynamic catch"));
  EXPECT_FALSE(r.baseline_round.valid);
}

TEST(GaitOptimizer, BadOptionsAreInputErrors) {
  const planner::Scenario s = planner::defaultScenario();
  GaitSearchOptions o;
  o.wall_spines = 0.0;
  EXPECT_THROW((void)optimiseGait(s, 1.0, {}, o), InputError);
  o = {};
  o.contingency_margin_min = 0.5;
  EXPECT_THROW((void)optimiseGait(s, 1.0, {}, o), InputError);
  o = {};
  o.rise_step = -1.0;
  EXPECT_THROW((void)optimiseGait(s, 1.0, {}, o), InputError);
  EXPECT_THROW((void)optimiseGait(s, 3.5, {}, {}), InputError);  // more than the robot's mass
  EXPECT_THROW((void)riseBound(s, 3.0, 4, {}), InputError);
  EXPECT_STREQ(toString(GaitLimit::kContingency), "contingency");
  EXPECT_THAT(describe(GaitLimit::kThrustLimit), HasSubstr("full thrust"));
}

}  // namespace
}  // namespace cliffhop::analysis
