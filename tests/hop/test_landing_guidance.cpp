#include "cliffhop/dynamics/landing_guidance.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "hop_test_support.hpp"

namespace cliffhop::hop {
namespace {

using test::marsHop;

// A full-thrust burn straight up for tb, then a coast to tf.
std::vector<dynamics::ThrustNode> burnCoast(double T, double tb, double tf) {
  return {{0.0, {0, 0, T}}, {tb, {0, 0, T}}, {tb, {0, 0, 0}}, {tf, {0, 0, 0}}};
}

TEST(LandingGuidance, TheLeverIsTheBurnsRemainingMoment) {
  const HopRequest req = marsHop({0, 0.15, 1.27});
  const dynamics::RobotModel model(req.robot, req.gravity);
  const double tb = 0.2, tf = 1.5;
  const dynamics::LandingGuidance g(model, burnCoast(12.0, tb, tf), req.start_W, 3.0, req.target_W);
  // G(t) = integral over the burning part of [t, tf] of (tf - s) ds.
  EXPECT_NEAR(g.lever(0.0), 0.5 * (tf * tf - (tf - tb) * (tf - tb)), 1e-12);
  EXPECT_NEAR(g.lever(0.1), 0.5 * ((tf - 0.1) * (tf - 0.1) - (tf - tb) * (tf - tb)), 1e-12);
  EXPECT_DOUBLE_EQ(g.lever(0.5), 0.0);
}

TEST(LandingGuidance, TheNominalTrajectoryIsTheRocketsOwn) {
  // A vertical burn of constant thrust T on a mass falling at T / (Isp g0): the velocity is
  // the rocket equation's, c ln(m0 / m) - g t; after the burn a parabola.
  const HopRequest req = marsHop({0, 0.15, 1.27});
  const dynamics::RobotModel model(req.robot, req.gravity);
  const double T = 12.0, tb = 0.3, tf = 1.2, m0 = 3.0, g0 = 3.71;
  const dynamics::LandingGuidance g(model, burnCoast(T, tb, tf), req.start_W, m0, req.target_W);
  const double c = req.robot.thruster.isp * 9.80665;
  const double mb = m0 - T / c * tb;
  const double vb = c * std::log(m0 / mb) - g0 * tb;
  EXPECT_NEAR(g.velocity(tb).z(), vb, 1e-9);
  EXPECT_NEAR(g.velocity(tf).z(), vb - g0 * (tf - tb), 1e-9);
  const double zb = g.position(tb).z() - req.start_W.z();
  EXPECT_NEAR(g.position(tf).z() - req.start_W.z(),
              zb + vb * (tf - tb) - 0.5 * g0 * (tf - tb) * (tf - tb), 1e-9);
  EXPECT_NEAR(g.position(tf).x(), req.start_W.x(), 1e-12);
  // Just after the burn, the coast's parabola, not a curve bent by the burn before it.
  const double tc = tb + 0.05;
  EXPECT_NEAR(g.velocity(tc).z(), vb - g0 * (tc - tb), 1e-9);
  EXPECT_NEAR(g.position(tc).z() - req.start_W.z(),
              zb + vb * (tc - tb) - 0.5 * g0 * (tc - tb) * (tc - tb), 1e-9);
}

TEST(LandingGuidance, OnTheNominalTheMissIsTheProfilesOwn) {
  // The optimised 1.27 m hop lands on its target when flown as a point mass: the zero-effort
  // miss of the nominal state is that miss at every instant.
  const HopRequest req = marsHop({0, 0.15, 1.27});
  const HopSolution sol = optimizeHop(req);
  ASSERT_EQ(sol.status, HopStatus::kOptimal);
  const std::vector<dynamics::ThrustNode> nodes = sol.thrustProfile();
  const dynamics::RobotModel model(req.robot, req.gravity);
  const dynamics::LandingGuidance g(model, nodes, req.start_W, req.takeoffMass(), req.target_W);
  EXPECT_LT((g.nominalLanding() - req.target_W).norm(), 1e-4);
  for (const double t : {0.0, 0.5 * sol.burn_time, sol.burn_time, 0.5 * sol.flight_time}) {
    dynamics::RobotState s;
    s.p_W = g.position(t);
    s.v_W = g.velocity(t);
    s.mass = req.takeoffMass();
    EXPECT_NEAR((g.miss(t, s) - (g.nominalLanding() - req.target_W)).norm(), 0.0, 1e-12) << t;
  }
  // 1 cm to the side at take-off is a miss of 1 cm to the side.
  dynamics::RobotState off;
  off.p_W = req.start_W + Eigen::Vector3d(0.01, 0, 0);
  EXPECT_NEAR(g.miss(0.0, off).x() - (g.nominalLanding() - req.target_W).x(), 0.01, 1e-12);
}

TEST(LandingGuidance, AGripOffItsSiteStillLandsOnTheTarget) {
  const HopRequest req = marsHop({0, 0.15, 1.27});
  const HopSolution sol = optimizeHop(req);
  ASSERT_EQ(sol.status, HopStatus::kOptimal);
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0, 0, -0.05)}) {
    ReplayOptions o;
    o.sample_interval = 0.0;
    o.start_W = req.start_W + offset;
    const HopReplay open = replayHop(sol, req, o);
    o.guided = true;
    const HopReplay guided = replayHop(sol, req, o);
    ASSERT_TRUE(open.ok && guided.ok);
    // Open-loop the robot lands where it would have, shifted by the offset.
    EXPECT_NEAR(open.landing_error, 0.05, 1e-3) << offset.transpose();
    // Guided: sideways and high starts are corrected in the burn; a low start (more rise than
    // a full-thrust burn gives) by thrust along the body in the coast, at more propellant.
    EXPECT_LT(guided.landing_error, 0.005) << offset.transpose();
    if (offset.z() < 0) {
      EXPECT_GT(guided.propellant, sol.propellant);
    }
  }
}

TEST(LandingGuidance, AHopOnPhobosLandsOnItsTargetGuidedAsOpenLoop) {
  // Phobos' inverse-square gravity: a 25 ms burn, then 23 s of coast. The guided flight lands
  // where the open-loop one does, on the target, without a push in the coast that the nominal
  // trajectory's error just after the burn would call for.
  HopRequest req = marsHop({0.3, 0.15, 1.5});
  req.gravity = dynamics::GravityField::of(*dynamics::findBody("phobos"));
  const HopSolution sol = optimizeHop(req);
  ASSERT_EQ(sol.status, HopStatus::kOptimal);
  ASSERT_GT(sol.flight_time, 20.0);
  ReplayOptions o;
  o.sample_interval = 0.0;
  const HopReplay open = replayHop(sol, req, o);
  o.guided = true;
  const HopReplay guided = replayHop(sol, req, o);
  ASSERT_TRUE(open.ok && guided.ok);
  EXPECT_LT(open.landing_error, 1e-3);
  EXPECT_LT(guided.landing_error, 1e-3);
  EXPECT_NEAR(guided.propellant, sol.propellant, 1e-6);  // nothing to correct
}

}  // namespace
}  // namespace cliffhop::hop
