// A hop held by a tether (HopRequest::reach): both optimisers keep the robot within the
// tether's length of its far end, at more propellant than the free hop, and agree on it.
#include <gtest/gtest.h>

#include <algorithm>

#include "hop_test_support.hpp"

#include "cliffhop/dynamics/body.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "cliffhop/hop/hop_shooting.hpp"

namespace cliffhop::hop {
namespace {

using test::marsHop;

// Farthest the hop's nodes go from \p anchor [m].
double farthest(const HopSolution& s, const Eigen::Vector3d& anchor) {
  double d = 0.0;
  for (const HopNode& n : s.nodes) d = std::max(d, (n.p_W - anchor).norm());
  return d;
}

// A level hop of 1.5 m on Phobos: its least-propellant arc is the slowest ballistic one, 45
// degrees out, its apex d / 4 = 0.375 m above the chord. A tether to a point 1 m below the
// chord's middle, 1.25 m from both ends, is 1.375 m from the apex: held to 1.3 m, the arc must
// stay flatter and faster.
struct LevelHopOnPhobos {
  HopRequest free = [] {
    HopRequest r = marsHop({1.5, 0.15, 0.0});
    r.gravity = dynamics::GravityField::of(*dynamics::findBody("phobos"));
    return r;
  }();
  Eigen::Vector3d anchor{0.75, 0.15, -1.0};
  double length{1.3};
  HopRequest held = [this] {
    HopRequest r = free;
    r.reach.push_back({anchor, length});
    return r;
  }();
};

TEST(TetherReach, AHopHeldByItsTetherStaysWithinReachAndPaysForIt) {
  const LevelHopOnPhobos c;
  const HopSolution loose = optimizeHop(c.free);
  ASSERT_EQ(loose.status, HopStatus::kOptimal) << loose.reason;
  EXPECT_GT(farthest(loose, c.anchor), c.length + 0.05);  // free, it would take the tether taut

  const HopSolution held = optimizeHop(c.held);
  ASSERT_EQ(held.status, HopStatus::kOptimal) << held.reason;
  EXPECT_LE(farthest(held, c.anchor), c.length + 1e-6);
  EXPECT_GT(held.propellant, loose.propellant * 1.01);
  EXPECT_LT(held.flight_time, loose.flight_time);  // flatter is faster
  EXPECT_NEAR((held.nodes.back().p_W - c.held.target_W).norm(), 0.0, 1e-6);

  // Flown in the 6-DOF model, between the nodes too, it stays within a centimetre of reach.
  ReplayOptions every;
  every.sample_interval = 0.05;
  const HopReplay flown = replayHop(held, c.held, every);
  ASSERT_TRUE(flown.ok);
  double worst = 0.0;
  for (const ReplaySample& s : flown.samples) {
    worst = std::max(worst, (s.state.p_W - c.anchor).norm());
  }
  EXPECT_LT(worst, c.length + 0.01);
}

TEST(TetherReach, TheShootingHoldsTheTetherTooAndAgreesWithIpopt) {
  const LevelHopOnPhobos c;
  const HopSolution ipopt = optimizeHop(c.held);
  const HopSolution shot = optimizeHopShooting(c.held);
  ASSERT_EQ(ipopt.status, HopStatus::kOptimal) << ipopt.reason;
  ASSERT_EQ(shot.status, HopStatus::kOptimal) << shot.reason;
  // The shooting holds the tether at its 12 clearance samples; its RK4 nodes between them may
  // pass a few millimetres beyond.
  EXPECT_LE(farthest(shot, c.anchor), c.length + 0.005);
  EXPECT_NEAR(shot.propellant / ipopt.propellant, 1.0, 0.02);
  const HopSolution free = optimizeHopShooting(c.free);
  ASSERT_EQ(free.status, HopStatus::kOptimal) << free.reason;
  EXPECT_GT(shot.propellant, free.propellant * 1.01);
}

TEST(TetherReach, ATetherThatDoesNotBindChangesNothing) {
  // Held to 2 m, the free arc (1.375 m at most from the anchor) is within reach: the same hop.
  LevelHopOnPhobos c;
  c.held.reach.front().length_m = 2.0;
  const HopSolution loose = optimizeHop(c.free);
  const HopSolution held = optimizeHop(c.held);
  ASSERT_EQ(loose.status, HopStatus::kOptimal) << loose.reason;
  ASSERT_EQ(held.status, HopStatus::kOptimal) << held.reason;
  EXPECT_NEAR(held.propellant / loose.propellant, 1.0, 1e-6);
  EXPECT_NEAR(held.flight_time / loose.flight_time, 1.0, 1e-4);
}

}  // namespace
}  // namespace cliffhop::hop
