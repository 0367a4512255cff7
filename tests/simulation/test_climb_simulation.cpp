#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/simulation/climb_simulation.hpp"

#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "cliffhop/core/error.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "gait_scenario.hpp"

namespace cliffhop::simulation {
namespace {

using ::testing::HasSubstr;

using test::gaitScenario;

// The fixed gait to 2.5 m on a flat wall of 30 spines a grip (8 hops, 12 s), made once.
const planner::Plan& shortPlan() {
  static const planner::Plan plan = [] {
    const planner::Scenario s = gaitScenario();
    const double spines = 30.0;
    const planner::FlatWallSites sites(
        -0.5, 2.0, -0.2, 6.0, 0.01,
        formation::GripCapacity::isotropic(spines * s.microspines.capacity_mean,
                                           s.microspines.pull_off_fraction));
    planner::PlanResult r = planner::planFixedGait(s, sites, 2.5);
    EXPECT_TRUE(r.solved()) << r.reason;
    r.plan.wall_spines = spines;
    return r.plan;
  }();
  return plan;
}

const SimulationResult& plainRun() {
  static const SimulationResult sim = simulateClimb(shortPlan());
  return sim;
}

const SimulationResult& openLoopRun() {
  static const SimulationResult sim = [] {
    SimulationOptions o;
    o.guided = false;
    return simulateClimb(shortPlan(), o);
  }();
  return sim;
}

TEST(ClimbSimulation, GuidedHopsLandOnTheirSites) {
  const planner::Plan& plan = shortPlan();
  const SimulationResult& sim = plainRun();
  const SimulationResult& open = openLoopRun();
  ASSERT_TRUE(sim.succeeded) << sim.message;
  EXPECT_EQ(sim.hops_simulated, plan.hops.size());
  ASSERT_EQ(sim.landing_errors.size(), plan.hops.size());
  // Flown open-loop, a top robot whose tether goes taut in its hop lands 4-10 cm short, and
  // its next hop starts there; guided, each hop aims at its site and corrects the pull as it
  // comes (not in the last 0.1 s), so that no grip is more than 2.4 cm off its site.
  EXPECT_GT(open.landing_error_worst, 0.05);
  EXPECT_GT(open.max_site_offset, 0.05);
  EXPECT_LT(sim.landing_error_worst, 0.03);
  EXPECT_LT(sim.max_site_offset, 0.3 * open.max_site_offset);
  EXPECT_NEAR(sim.height, plan.totals.height_climbed, 0.03);
  EXPECT_NEAR(sim.time, plan.totals.time, 1e-9);
  // That costs propellant beyond the plan's, a few per cent, and never much less than it.
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_NEAR(sim.propellant_used[r], plan.totals.propellant_used[r],
                0.05 * plan.totals.propellant_used[r])
        << "robot " << r + 1;
  }
}

TEST(ClimbSimulation, ThePlanClimbsAsPlanned) {
  const planner::Plan& plan = shortPlan();
  const SimulationResult& sim = openLoopRun();
  ASSERT_TRUE(sim.succeeded) << sim.message;
  EXPECT_EQ(sim.hops_simulated, plan.hops.size());
  EXPECT_EQ(sim.recovery_hops, 0u);
  EXPECT_TRUE(sim.failed_grips.empty());
  EXPECT_TRUE(sim.let_go.empty());
  // The hops were optimised without the tethers, which pull on a robot in flight: a top
  // robot's tether goes taut near the end of its hop (< 3 N) and it lands about 10 cm short,
  // the others within millimetres to centimetres (with tethers slack all the way the replay's
  // 1 mm). Heights follow the plan's to that.
  EXPECT_LT(sim.landing_error_worst, 0.15);
  EXPECT_LT(sim.landing_error_mean, 0.03);
  EXPECT_LT(sim.max_site_offset, 0.2);
  EXPECT_NEAR(sim.height, plan.totals.height_climbed, 0.15);
  EXPECT_NEAR(sim.time, plan.totals.time, 1e-9);
  EXPECT_DOUBLE_EQ(sim.extra_time, 0.0);
  // The engine burns what the profile commands: dm/dt = -|T| / (Isp g0) integrated to the
  // integrator's tolerance (1e-8 relative on a 3 kg mass), against the plan's propellant from
  // the same profile. Only clamping (an empty tank) could differ, and it does not happen.
  ASSERT_EQ(sim.propellant_used.size(), 4u);
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_NEAR(sim.propellant_used[r], plan.totals.propellant_used[r],
                1e-6 * plan.totals.propellant_used[r])
        << "robot " << r + 1;
  }
  EXPECT_DOUBLE_EQ(sim.extra_propellant, 0.0);
  // Loads: the grips hold with margin, the tethers stay short of their stop.
  EXPECT_GT(sim.min_anchor_margin, 1.0);
  EXPECT_LT(sim.peak_anchor_load, sim.grip_capacity);
  EXPECT_LT(sim.max_tether_length, plan.scenario.tethers.max_length);
  EXPECT_GT(sim.max_tether_tension, 0.0);
  // The trajectory is sampled over the whole climb.
  ASSERT_FALSE(sim.samples.empty());
  EXPECT_NEAR(sim.samples.back().t, sim.time, 1e-9);
}

TEST(ClimbSimulation, AnchorsAtRestCarryTheFormationsWeight) {
  const SimulationResult& sim = plainRun();
  double up = 0.0;
  for (const auto& f : sim.start_contact_forces) up += f.z();
  const double weight = 4 * 3.0 * 3.71;
  EXPECT_NEAR(sim.start_weight, weight, 1e-9);
  EXPECT_NEAR(up, weight, 1e-6);
}

TEST(ClimbSimulation, AFailedGripHangsAndRecovers) {
  SimulationOptions o;
  o.fail_grips = {{1, 2}};
  const SimulationResult sim = simulateClimb(shortPlan(), o);
  const SimulationResult& plain = plainRun();
  ASSERT_TRUE(sim.succeeded) << sim.message;
  ASSERT_EQ(sim.failed_grips.size(), 1u);
  const FailedGripEvent& ev = sim.failed_grips.front();
  EXPECT_EQ(ev.robot, 1);
  EXPECT_EQ(ev.hop, 2);
  EXPECT_TRUE(ev.recovered);
  EXPECT_GT(ev.drop, 0.1);  // it hung well below its site (Fig. 11)
  EXPECT_GT(ev.recovered_time, ev.recovery_start);
  EXPECT_EQ(sim.recovery_hops, 1u);
  EXPECT_TRUE(sim.let_go.empty());  // the others held it
  // Robot 1's z drops after the slip, then comes back.
  double z_min = 1e9;
  for (const auto& s : sim.samples) {
    if (s.t > ev.time && s.t < ev.recovery_start) z_min = std::min(z_min, s.robots[0].z());
  }
  EXPECT_LT(z_min, 1.5 + 2 * 1.27 - 0.1);
  EXPECT_LE(ev.lowest_z, z_min + 0.05);
  EXPECT_NEAR(sim.height, plain.height, 0.15);
  EXPECT_GT(sim.extra_propellant, 0.0);
  EXPECT_GT(sim.propellant_used[0], plain.propellant_used[0]);
  // Robot 2 flies its hops as before; only its guidance answers the different pull of its
  // tether while robot 1 hangs.
  EXPECT_NEAR(sim.propellant_used[1], plain.propellant_used[1], 1e-3 * plain.propellant_used[1]);
  EXPECT_GT(sim.time, plain.time + 1.0);
  EXPECT_NEAR(sim.time - plain.time, sim.extra_time, 1e-6);
}

// shortPlan with its last hop's thrust turned \p degrees about the wall's normal (y): flown
// open-loop, the robot goes off to the side of its site.
planner::Plan withLastHopTurned(double degrees) {
  planner::Plan plan = shortPlan();
  const Eigen::AngleAxisd turn(degrees * std::acos(-1.0) / 180.0, Eigen::Vector3d::UnitY());
  for (dynamics::ThrustNode& p : plan.hops.back().thrust) p.thrust_W = turn * p.thrust_W;
  return plan;
}

// Open-loop (no guidance to correct a hop), every hop flown on its planned profile and no
// landing corrected, trajectory sampled every \p sample_interval [s] (0: none).
SimulationOptions asPlannedOpenLoop(double sample_interval) {
  SimulationOptions o;
  o.guided = false;
  o.sample_interval = sample_interval;
  o.correct_misses = false;
  o.replan_misses = false;
  return o;
}

TEST(ClimbSimulation, ARobotThatGripsOffItsSiteHopsBackToIt) {
  // The plan's last hop with its thrust turned 20 degrees about the wall's normal, flown
  // open-loop (no guidance to correct it): the robot lands decimetres to the side of its site.
  const planner::Plan plan = withLastHopTurned(20.0);
  const planner::PlannedHop& last = plan.hops.back();
  const auto r = static_cast<std::size_t>(last.robot - 1);
  // The hop flies as planned (ARobotWhosePlannedHopWouldMissReSolvesIt re-solves it).
  SimulationOptions o = asPlannedOpenLoop(0.0);
  const SimulationResult left = simulateClimb(plan, o);
  EXPECT_FALSE(left.succeeded);
  EXPECT_THAT(left.message, HasSubstr("robot " + std::to_string(r + 1) + " ends"));
  EXPECT_GT(left.max_site_offset, o.site_tolerance);
  EXPECT_EQ(left.correction_hops, 0u);

  // Corrected: it hops back from where it gripped (Ipopt from rest there, aimed by trial
  // flights) and ends within 5 cm of its site; the hop back is counted, in propellant and time.
  o.correct_misses = true;
  const SimulationResult sim = simulateClimb(plan, o);
  ASSERT_TRUE(sim.succeeded) << sim.message;
  EXPECT_GE(sim.correction_hops, 1u);
  EXPECT_EQ(sim.corrections_failed, 0u);
  EXPECT_EQ(sim.hops_simulated, plan.hops.size());
  EXPECT_GT(sim.correction_propellant, 0.0);
  EXPECT_NEAR(sim.propellant_used[r], left.propellant_used[r] + sim.correction_propellant, 1e-6);
  EXPECT_GT(sim.time, left.time);
  EXPECT_NEAR(sim.time - left.time, sim.extra_time, 1e-9);  // the hop back's flight
  // Only the corrected robot burns more.
  for (std::size_t k = 0; k < 4; ++k) {
    if (k != r) {
      EXPECT_NEAR(sim.propellant_used[k], left.propellant_used[k], 1e-9) << k + 1;
    }
  }
  // The correction is not a planned hop: the landing errors are the plan's hops' only.
  EXPECT_EQ(sim.landing_errors.size(), plan.hops.size());
  EXPECT_NEAR(sim.landing_errors.back(), left.landing_errors.back(), 1e-9);
}

TEST(ClimbSimulation, ARobotWhosePlannedHopWouldMissReSolvesIt) {
  // The last hop's thrust turned 20 degrees, flown open-loop, lands decimetres off its site
  // (ARobotThatGripsOffItsSiteHopsBackToIt). Re-solved before take-off from where the robot
  // grips, it lands within 5 cm of the site: no correction hop, and only the re-solved
  // flight's propellant counted.
  const planner::Plan plan = withLastHopTurned(20.0);
  const planner::PlannedHop& last = plan.hops.back();
  const auto r = static_cast<std::size_t>(last.robot - 1);
  SimulationOptions o = asPlannedOpenLoop(0.05);
  const SimulationResult planned = simulateClimb(plan, o);
  ASSERT_FALSE(planned.succeeded);
  ASSERT_GT(planned.landing_errors.back(), o.site_tolerance);

  o.replan_misses = true;
  const SimulationResult sim = simulateClimb(plan, o);
  ASSERT_TRUE(sim.succeeded) << sim.message;
  EXPECT_EQ(sim.replanned_hops, 1u);
  EXPECT_EQ(sim.replans_failed, 0u);
  EXPECT_EQ(sim.correction_hops, 0u);
  EXPECT_EQ(sim.hops_simulated, plan.hops.size());
  EXPECT_LT(sim.landing_errors.back(), 0.05);
  // The earlier hops are flown as before; the re-solved hop is a least-propellant hop from
  // rest, cheaper than the turned profile's.
  for (std::size_t k = 0; k + 1 < plan.hops.size(); ++k) {
    EXPECT_NEAR(sim.landing_errors[k], planned.landing_errors[k], 1e-9) << k + 1;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    if (k != r) {
      EXPECT_NEAR(sim.propellant_used[k], planned.propellant_used[k], 1e-9) << k + 1;
    }
  }
  EXPECT_LT(sim.propellant_used[r], planned.propellant_used[r]);
  // The planned flight it replaced leaves no trace in the recorded trajectory: one sample per
  // interval, in order.
  for (std::size_t k = 1; k < sim.samples.size(); ++k) {
    ASSERT_GT(sim.samples[k].t, sim.samples[k - 1].t) << k;
  }
  EXPECT_NEAR(sim.samples.back().robots[r].x(), last.to_W.x(), 0.05);
  EXPECT_NEAR(sim.samples.back().robots[r].z(), last.to_W.z(), 0.05);
}

TEST(ClimbSimulation, AHopWhosePlannedFlightWouldPullAnAnchorOffIsReSolved) {
  // Grips of 10 spines (15 N) hold the plain climb and a hopping robot's tether, not much more
  // (GripsTooWeakToHoldAFallReportTheFall). The last hop's thrust turned 30 degrees about the
  // wall's normal, flown open-loop, carries the robot metres to the side until its tether pulls
  // the anchors off; re-solved before take-off it lands on its site and nothing lets go.
  planner::Plan plan = withLastHopTurned(30.0);
  plan.wall_spines = 10.0;
  const planner::PlannedHop& last = plan.hops.back();
  SimulationOptions o = asPlannedOpenLoop(0.0);
  o.correct_misses = true;  // a correction would be counted: the re-solved hop needs none
  const SimulationResult planned = simulateClimb(plan, o);
  EXPECT_FALSE(planned.succeeded);
  EXPECT_FALSE(planned.let_go.empty());
  EXPECT_THAT(planned.message, HasSubstr("in flight: robot " + std::to_string(last.robot) +
                                         " on hop " + std::to_string(plan.hops.size())));

  o.replan_misses = true;
  const SimulationResult sim = simulateClimb(plan, o);
  ASSERT_TRUE(sim.succeeded) << sim.message;
  EXPECT_TRUE(sim.let_go.empty());
  EXPECT_EQ(sim.replanned_hops, 1u);
  EXPECT_EQ(sim.replans_failed, 0u);
  EXPECT_EQ(sim.correction_hops, 0u);
  EXPECT_LT(sim.landing_errors.back(), 0.05);
  EXPECT_NEAR(sim.height, sim.planned_height, 0.1);
}

TEST(ClimbSimulation, GripsTooWeakToHoldAFallReportTheFall) {
  planner::Plan plan = shortPlan();
  // 15 N a grip: each anchor holds itself and the pull of a hopping robot's tether, not the
  // snatch of a falling one.
  plan.wall_spines = 10.0;
  const SimulationResult plain = simulateClimb(plan);
  EXPECT_TRUE(plain.succeeded) << plain.message;
  SimulationOptions o;
  o.fail_grips = {{1, 1}};
  const SimulationResult sim = simulateClimb(plan, o);
  EXPECT_FALSE(sim.succeeded);
  EXPECT_FALSE(sim.let_go.empty());
  EXPECT_EQ(sim.let_go.size(), sim.let_go_times.size());
  EXPECT_GE(sim.let_go_times.front(), sim.failed_grips.front().time);
  EXPECT_THAT(sim.message, HasSubstr("falls"));
}

TEST(ClimbSimulation, EachAnchorHoldsWhatItsSiteHolds) {
  // The plan's 30-spine grips hold a slipping robot's fall (AFailedGripHangsAndRecovers); the
  // same sites rated at 10 spines a grip (given as the plan's site source, as a terrain's are)
  // do not.
  const planner::Plan& plan = shortPlan();
  const planner::Scenario s = gaitScenario();
  const planner::FlatWallSites weak(
      -0.5, 2.0, -0.2, 6.0, 0.01,
      formation::GripCapacity::isotropic(10.0 * s.microspines.capacity_mean,
                                         s.microspines.pull_off_fraction));
  SimulationOptions o;
  o.fail_grips = {{1, 1}};
  const SimulationResult strong = simulateClimb(plan, o);
  EXPECT_TRUE(strong.succeeded) << strong.message;
  o.sites = &weak;
  const SimulationResult sim = simulateClimb(plan, o);
  EXPECT_FALSE(sim.succeeded);
  EXPECT_FALSE(sim.let_go.empty());
  EXPECT_THAT(sim.message, HasSubstr("falls"));
}

TEST(ClimbSimulation, FailGripSpecsAreChecked) {
  const FailGrip f = parseFailGrip("robot=2,hop=3");
  EXPECT_EQ(f.robot, 2);
  EXPECT_EQ(f.hop, 3);
  EXPECT_EQ(parseFailGrip("hop=1,robot=4").robot, 4);
  EXPECT_THROW((void)parseFailGrip("robot=2"), InputError);
  EXPECT_THROW((void)parseFailGrip("robot=x,hop=1"), InputError);
  EXPECT_THROW((void)parseFailGrip("robot=1,hop=1,foo=2"), InputError);
  try {
    validateFailGrips(shortPlan(), {{5, 1}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "fail_grips");
    EXPECT_THAT(e.detail(), HasSubstr("robot=5 does not exist"));
  }
  EXPECT_THROW(validateFailGrips(shortPlan(), {{1, 3}}), InputError);  // robot 1 has 2 hops
  EXPECT_NO_THROW(validateFailGrips(shortPlan(), {{1, 2}}));
}

TEST(ClimbSimulation, CsvHasEveryRobotAndTheCentre) {
  const std::string csv = samplesCsv(plainRun());
  EXPECT_THAT(csv.substr(0, csv.find('\n')),
              ::testing::StartsWith("t_s,r1_x_m,r1_y_m,r1_z_m,r2_x_m"));
  EXPECT_THAT(csv.substr(0, csv.find('\n')), HasSubstr("centre_z_m"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            plainRun().samples.size() + 1);
}

}  // namespace
}  // namespace cliffhop::simulation
