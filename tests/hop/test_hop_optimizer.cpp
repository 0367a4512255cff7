#include "cliffhop/hop/hop_optimizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/hop/hop_replay.hpp"

namespace cliffhop::hop {
namespace {

HopRequest straightUp(double rise, double g = 3.71) {
  HopRequest r;
  r.gravity = dynamics::GravityField::uniform(g);
  r.start_W = Eigen::Vector3d(0, r.robot.radius(), 0);
  r.target_W = Eigen::Vector3d(0, r.robot.radius(), rise);
  return r;
}

TEST(HopOptimizer, StraightUpIsTheBurnCoastClosedForm) {
  // Flat vertical wall, uniform gravity, no approach constraint, no clearance margin: the
  // least-propellant hop is a full-thrust burn and a coast to the apex.
  for (double rise : {0.5, 1.27, 3.0}) {
    const HopRequest req = straightUp(rise);
    const HopSolution s = optimizeHop(req);
    ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason;
    const auto ref = burnCoastForRise(req.robot.mass, req.robot.thruster.thrust_max,
                                      req.robot.thruster.isp, 3.71, rise);
    ASSERT_TRUE(ref);
    EXPECT_NEAR(s.propellant / ref->propellant, 1.0, 0.005) << rise;
    EXPECT_NEAR(s.burn_time / ref->burn_time, 1.0, 0.01) << rise;
    EXPECT_NEAR(s.flight_time / ref->flight_time, 1.0, 0.01) << rise;
    EXPECT_GT(s.propellant, s.impulsive_bound) << rise;
    // Arrives at the apex: the cost is quadratic in a late arrival, so a few cm/s is converged.
    EXPECT_LT(s.touchdown_speed, 0.02) << rise;
  }
}

TEST(HopOptimizer, NeverBelowTheImpulsiveBound) {
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(1.0, 0.15, 1.0), Eigen::Vector3d(-0.5, 0.15, 2.0),
        Eigen::Vector3d(0.3, 0.15, 0.2)}) {
    HopRequest req = straightUp(0.0);
    req.target_W = target;
    const HopSolution s = optimizeHop(req);
    ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason << " " << target.transpose();
    EXPECT_GE(s.propellant, s.impulsive_bound);
    EXPECT_LE(s.touchdown_speed, req.limits.touchdown_speed_max + 1e-6);
    EXPECT_LE(s.nodes.back().v_W.z(), 1e-9);
    EXPECT_NEAR((s.nodes.back().p_W - target).norm(), 0.0, 1e-6);
    // Node times never step back, not even by rounding at a phase switch (plan files reject it).
    for (std::size_t k = 1; k < s.nodes.size(); ++k) EXPECT_GE(s.nodes[k].t, s.nodes[k - 1].t) << k;
  }
}

TEST(HopOptimizer, ArrivesFallingAtTheDescentSpeed) {
  // Straight up with a required descent v at touchdown, the least propellant is the burn-coast
  // whose apex lies v^2 / 2g above the target (energy), and the arrival is at exactly v.
  HopRequest req = straightUp(1.27);
  req.limits.descent_speed_min = 0.3;
  const HopSolution s = optimizeHop(req);
  ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason;
  EXPECT_NEAR(s.nodes.back().v_W.z(), -0.3, 1e-6);
  const double g = 3.71;
  const auto ref = burnCoastForRise(req.robot.mass, req.robot.thruster.thrust_max,
                                    req.robot.thruster.isp, g, 1.27 + 0.09 / (2 * g));
  const auto apex = burnCoastForRise(req.robot.mass, req.robot.thruster.thrust_max,
                                     req.robot.thruster.isp, g, 1.27);
  ASSERT_TRUE(ref && apex);
  EXPECT_NEAR(s.propellant / ref->propellant, 1.0, 1e-4);
  EXPECT_GT(s.propellant / apex->propellant, 1.002);  // distinguishably dearer than at the apex
}

TEST(HopOptimizer, WarmAndColdStartsFindTheSameHop) {
  // The warm start (the default) changes how Ipopt starts, not what it finds: straight up,
  // slanted, a hop through an approach cone, and a level hop that needs a braking burn.
  HopRequest cone = straightUp(0.5);
  cone.target_W = Eigen::Vector3d(1.0, 0.15, 0.5);
  cone.limits.approach_min_deg = 10.0;
  cone.limits.approach_max_deg = 60.0;
  HopRequest level = straightUp(0.0);
  level.target_W = Eigen::Vector3d(2.0, 0.15, 0.0);
  HopRequest slanted = straightUp(1.27);
  slanted.target_W.x() = 0.8;
  HopOptimizerOptions cold;
  cold.warm_start = false;
  for (const HopRequest& req : {straightUp(1.27), slanted, cone, level}) {
    const HopSolution w = optimizeHop(req);
    const HopSolution c = optimizeHop(req, cold);
    ASSERT_EQ(w.status, HopStatus::kOptimal) << w.reason;
    ASSERT_EQ(c.status, HopStatus::kOptimal) << c.reason;
    EXPECT_NEAR(w.propellant / c.propellant, 1.0, 1e-6) << req.target_W.transpose();
    EXPECT_NEAR(w.flight_time / c.flight_time, 1.0, 1e-4) << req.target_W.transpose();
    EXPECT_LE(w.touchdown_speed, req.limits.touchdown_speed_max + 1e-6);
  }
}

TEST(HopOptimizer, AWarmStartThatStallsFallsBackOnTheColdStart) {
  // One iteration cannot converge: the answer is the cold start's, and the iterations count both.
  const HopRequest req = straightUp(1.27);
  HopOptimizerOptions stalled;
  stalled.warm_iterations = 1;
  HopOptimizerOptions cold;
  cold.warm_start = false;
  const HopSolution s = optimizeHop(req, stalled);
  const HopSolution c = optimizeHop(req, cold);
  ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason;
  EXPECT_DOUBLE_EQ(s.propellant, c.propellant);
  EXPECT_EQ(s.iterations, c.iterations + 1);
}

TEST(HopOptimizer, ALevelHopBrakes) {
  // The slowest coast to a target 2 m across lands at about 2.6 m/s: the hop brakes before
  // touchdown, and is the hop the braking mesh alone finds.
  HopRequest req = straightUp(0.0);
  req.target_W = Eigen::Vector3d(2.0, 0.15, 0.0);
  const HopSolution s = optimizeHop(req);
  ASSERT_EQ(s.status, HopStatus::kOptimal) << s.reason;
  EXPECT_LE(s.touchdown_speed, req.limits.touchdown_speed_max + 1e-6);
  EXPECT_GT(s.nodes.back().thrust_W.norm(), 0.0);  // thrusting at touchdown: braking
  HopOptimizerOptions braking;
  braking.mesh.brake_intervals = 3;
  const HopSolution b = optimizeHop(req, braking);
  ASSERT_EQ(b.status, HopStatus::kOptimal) << b.reason;
  EXPECT_NEAR(s.propellant / b.propellant, 1.0, 1e-6);
}

TEST(HopOptimizer, IpoptOptionsOfOneSolveDoNotReachTheNext) {
  // Every solve runs on a clone of one Ipopt application: an option given to one solve, valid
  // or not, must not reach the next.
  const HopRequest req = straightUp(1.27);
  const HopSolution before = optimizeHop(req);
  HopOptimizerOptions unknown;
  unknown.ipopt.options = {{"no_such_option", "1"}};
  const HopSolution bad = optimizeHop(req, unknown);
  EXPECT_EQ(bad.status, HopStatus::kNotConverged);
  EXPECT_NE(bad.reason.find("no_such_option"), std::string::npos) << bad.reason;
  HopOptimizerOptions capped;
  capped.ipopt.options = {{"max_iter", "1"}};
  capped.mesh.brake_intervals = 3;  // no retry: the one capped solve
  EXPECT_EQ(optimizeHop(req, capped).status, HopStatus::kNotConverged);
  const HopSolution after = optimizeHop(req);
  ASSERT_EQ(after.status, HopStatus::kOptimal) << after.reason;
  EXPECT_EQ(after.iterations, before.iterations);
  EXPECT_DOUBLE_EQ(after.propellant, before.propellant);
}

TEST(HopOptimizer, AStartOverlappingTheRockIsEasedByTheContactAllowance) {
  // A wall y = 0 given as terrain, and a hop 1 m up that starts with the sphere 3 cm into it
  // (where a robot that landed off its site may be): every node next to the start must clear
  // the rock by the full radius, so the optimiser has to get it out first, from rest.
  HopRequest req = straightUp(1.0);
  const double r = req.robot.radius();
  req.start_W.y() = r - 0.03;
  req.terrain = SignedDistance{[](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    if (grad) *grad = Eigen::Vector3d::UnitY();
    return p.y();
  }};
  const HopSolution strict = optimizeHop(req);
  ASSERT_EQ(strict.status, HopStatus::kOptimal) << strict.reason;
  // Allowed 4 cm at its ends, tapering to none mid-flight: each node keeps the tapered
  // clearance, mid-flight the sphere is off the rock, and the looser hop costs no more.
  req.limits.contact_allowance = 0.04;
  EXPECT_DOUBLE_EQ(req.limits.clearanceRequired(0.0, r), r - 0.04);
  EXPECT_DOUBLE_EQ(req.limits.clearanceRequired(0.5, r), r);
  const HopSolution hop = optimizeHop(req);
  ASSERT_EQ(hop.status, HopStatus::kOptimal) << hop.reason;
  const auto n = hop.nodes.size();
  ASSERT_GT(n, 4u);
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const double s = static_cast<double>(j) / static_cast<double>(n - 1);
    EXPECT_GE(hop.nodes[j].p_W.y(), req.limits.clearanceRequired(s, r) - 1e-6) << j;
  }
  EXPECT_GE(hop.nodes[n / 2].p_W.y(), r - 1e-6);
  EXPECT_NEAR((hop.nodes.back().p_W - req.target_W).norm(), 0.0, 1e-6);
  // Strict, it first works the sphere out of the rock in a long, dear hop (9.2 g, 3.0 s);
  // eased, 5.6 g in 1.9 s, still more than the burn-coast hop of 1 m straight up from the
  // wall (4.4 g, 1.3 s): it has 3 cm to come out by the time the allowance has tapered off.
  const auto ref = burnCoastForRise(req.robot.mass, req.robot.thruster.thrust_max,
                                    req.robot.thruster.isp, 3.71, 1.0);
  ASSERT_TRUE(ref);
  EXPECT_LT(hop.propellant, 0.75 * strict.propellant);
  EXPECT_GT(hop.propellant, ref->propellant);
}

// Signed distance from p to the box of centre c and half-sizes h [m].
double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

TEST(HopOptimizer, AHopNoFullThrustBurnMakesIsSolvedThrottled) {
  // The robot grips in a groove between two fins of rock (0.1 m thick, 0.4 m proud of the
  // wall, from 0.5 m below it to 0.5 m above), and its target is 0.6 m across and 0.8 m up,
  // beyond the right fin: it must rise out of the groove before it turns across, and the
  // 0.02 N m wheels do not turn the thrust that far within a full-thrust burn. Ipopt finds no
  // full-thrust hop; throttled, the burn is long enough for the turn.
  HopRequest req = straightUp(0.0);
  const double r = req.robot.radius();
  req.target_W = Eigen::Vector3d(0.6, r, 0.8);
  auto rock = [](const Eigen::Vector3d& p) {
    double d = p.y();
    for (double side : {-1.0, 1.0}) {
      d = std::min(d, boxDistance(p, Eigen::Vector3d(side * 0.22, 0.2, 0.0),
                                  Eigen::Vector3d(0.05, 0.2, 0.5)));
    }
    return d;
  };
  req.terrain = SignedDistance{[rock](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    if (grad) {
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d e = 1e-6 * Eigen::Vector3d::Unit(i);
        (*grad)(i) = (rock(p + e) - rock(p - e)) / 2e-6;
      }
    }
    return rock(p);
  }};
  HopOptimizerOptions bang_bang;
  bang_bang.throttle_fallback = false;
  const HopSolution full = optimizeHop(req, bang_bang);
  EXPECT_NE(full.status, HopStatus::kOptimal);

  const HopSolution hop = optimizeHop(req);
  ASSERT_EQ(hop.status, HopStatus::kOptimal) << hop.reason;
  EXPECT_GT(hop.iterations, full.iterations);  // the full-thrust solves count too
  EXPECT_NEAR((hop.nodes.back().p_W - req.target_W).norm(), 0.0, 1e-6);
  EXPECT_GE(hop.propellant, hop.impulsive_bound);
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < hop.nodes.size(); ++j) {
    const HopNode& n = hop.nodes[j];
    if (j > 0 && j + 1 < hop.nodes.size()) {
      EXPECT_GE(rock(n.p_W), r - 1e-6) << j;
    }
    EXPECT_LE(n.thrust_W.norm(), req.robot.thruster.thrust_max * (1.0 + 1e-9)) << j;
    if (n.t < hop.burn_time) least = std::min(least, n.thrust_W.norm());
  }
  EXPECT_LT(least, 0.5 * req.robot.thruster.thrust_max);  // throttled in the burn
  // The robot can fly it: the 6-DOF replay with the PD loop through the 0.02 N m wheels lands
  // within 0.2 m of the target (0.14 m measured).
  ReplayOptions replay;
  replay.sample_interval = 0.0;
  const HopReplay flown = replayHop(hop, req, replay);
  ASSERT_TRUE(flown.ok) << flown.message;
  EXPECT_LT(flown.landing_error, 0.2);
}

TEST(HopOptimizer, ThrustToWeightOfOneIsInfeasibleAndSaysSo) {
  HopRequest req = straightUp(1.0);
  req.robot.thruster.thrust_max = req.robot.mass * 3.71;
  const HopSolution s = optimizeHop(req);
  EXPECT_EQ(s.status, HopStatus::kInfeasible);
  EXPECT_NE(s.reason.find("thrust-to-weight"), std::string::npos) << s.reason;
}

TEST(HopOptimizer, TooLittlePropellantIsInfeasible) {
  HopRequest req = straightUp(50.0);
  req.robot.propellant = 0.01;
  const HopSolution s = optimizeHop(req);
  EXPECT_EQ(s.status, HopStatus::kInfeasible);
  EXPECT_NE(s.reason.find("impulsive bound"), std::string::npos) << s.reason;
}

}  // namespace
}  // namespace cliffhop::hop
