// The climb on OMPL's interfaces: the stance state space's contract, the coarse route, the
// objectives, our stance search and OMPL's own control planners on the same problem, and
// ompl::tools::Benchmark over them.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "cliffhop/core/enclosing_ball.hpp"
#include "cliffhop/planner/climb_problem.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/ompl/climb_objectives.hpp"
#include "cliffhop/planner/ompl/climb_setup.hpp"
#include "cliffhop/planner/ompl/climb_validity.hpp"
#include "cliffhop/planner/ompl/stance_goal.hpp"
#include "cliffhop/planner/ompl/stance_search_planner.hpp"
#include "cliffhop/planner/stance_search.hpp"
#include "cliffhop/planner/start_stance.hpp"
#include "masked_wall.hpp"

namespace cliffhop::planner {
namespace {

namespace ob = ompl::base;
using ::testing::HasSubstr;

const HopCostModel& marsTable() {
  static const HopCostModel m = [] {
    HopTableGrid g;
    g.rise_min = -0.5;
    g.rise_max = 2.0;
    g.rise_step = 0.25;
    g.across_max = 1.5;
    g.across_step = 0.25;
    g.mass_levels = 2;
    return HopCostModel(dynamics::RobotParams{}, dynamics::GravityField::uniform(3.71),
                        hop::HopLimits{}, g);
  }();
  return m;
}

/// A flat wall with a band of unusable sites (a polished slab) across it, but for a gap.
// A slab of bare rock from slab_z0 to slab_z1 across the wall (x -0.5 to 6 m), but for a gap
// from gap_x0 to gap_x1.
test::MaskedWall slabWall(double slab_z0, double slab_z1, double gap_x0, double gap_x1) {
  return test::MaskedWall(-0.5, 6.0, -0.2, 12.0, 0.1,
                          {{-1.0, gap_x0, slab_z0, slab_z1}, {gap_x1, 7.0, slab_z0, slab_z1}});
}

struct Climb {
  Scenario scenario = defaultScenario();
  FlatWallSites sites{-0.5, 2.5, -0.2, 8.0, 0.1, formation::GripCapacity::isotropic(45.0, 0.1)};
  std::shared_ptr<const ClimbProblem> problem;
  explicit Climb(double goal, SearchObjective objective = {}) {
    std::string why;
    const auto start = layoutStance(scenario, sites, 0.05, why);
    problem = std::make_shared<const ClimbProblem>(scenario, sites, marsTable(), start, goal,
                                                   ClimbRules{}, objective);
  }
};

TEST(ClimbProblem, OnAFlatWallTheDistanceToGoIsTheHeightToClimb) {
  const Climb c(3.0);
  const ClimbProblem& p = *c.problem;
  const double goal_z = p.startZ() + 3.0;
  for (std::size_t i = 0; i < c.sites.size(); i += 37) {
    const double z = c.sites.site(i).position.z();
    EXPECT_NEAR(p.toGo(static_cast<std::uint32_t>(i)), std::max(0.0, goal_z - z), 1e-9) << i;
  }
}

TEST(ClimbProblem, TethersMustBeAbleToStaySlackInFlight) {
  // The start is the paper's 1.5 m square: its robots fit in a ball of radius 1.06 m (half the
  // diagonal) about the hub. With tethers of rest length 1.1 m all can be slack. Robot 4, at
  // the square's lower left corner, hopping 0.3 m up keeps the four in that ball; hopping
  // 0.5 m out to the left it is 2.5 m from the opposite corner: no ball of 1.1 m holds them.
  Climb c(3.0);
  c.scenario.tethers.rest_length = 1.1;
  const ClimbProblem p(c.scenario, c.sites, marsTable(), c.problem->start(), 3.0);
  const std::vector<std::uint32_t> a = p.start();
  const double r = c.scenario.robot.radius();
  auto moved = [&](const Eigen::Vector3d& by) {
    std::vector<std::uint32_t> b = a;
    b[3] = *c.sites.nearestUsable(c.sites.site(a[3]).position + by, 0.06);
    return b;
  };
  const auto up = moved({0.0, 0.0, 0.3});
  const auto out = moved({-0.5, 0.0, 0.0});
  auto radius = [&](const std::vector<std::uint32_t>& stance) {
    std::vector<Eigen::Vector3d> centres;
    for (std::uint32_t s : stance) centres.push_back(c.sites.robotCentre(s, r));
    return enclosingBall(centres).radius;
  };
  EXPECT_NEAR(radius(a), 1.5 / std::sqrt(2.0), 0.01);
  EXPECT_LT(radius(up), 1.1);
  EXPECT_GT(radius(out), 1.1);
  EXPECT_TRUE(p.slackInFlight(a, a));
  EXPECT_TRUE(p.slackInFlight(a, up));
  EXPECT_FALSE(p.slackInFlight(a, out));
  // The rule is the motion validator's: the search never takes that hop.
  ClimbRules off;
  off.flight_slack = -1.0;
  const ClimbProblem unruled(c.scenario, c.sites, marsTable(), a, 3.0, off);
  EXPECT_TRUE(unruled.slackInFlight(a, out));
}

TEST(ClimbProblem, OnlyTheFlyingRobotsTethersMustStaySlack) {
  // A chain 1-2-3 of 1 m tethers: robots 2 and 3 grip 1.4 m apart, their tether taut between
  // two anchors (the statics hold it), robot 1 0.8 m beside robot 2. Robot 1 hopping 0.3 m up
  // stays within 1 m of robot 2: nothing pulls it, whatever holds 2 and 3 together. Robot 3
  // hopping 0.3 m up flies on a taut tether.
  Scenario s = defaultScenario();
  s.formation.robots = 3;
  s.tethers.topology = formation::TetherTopology::kChain;
  s.tethers.rest_length = 1.0;
  s.formation.positions = {{0.0, 0, 0.0}, {0.8, 0, 0.0}, {2.2, 0, 0.0}};
  s.resolve();
  const FlatWallSites wall(-0.5, 3.0, -0.2, 3.0, 0.1,
                           formation::GripCapacity::isotropic(45.0, 0.1));
  std::string why;
  const auto a = layoutStance(s, wall, 0.05, why);
  ASSERT_FALSE(a.empty()) << why;
  const ClimbProblem p(s, wall, marsTable(), a, 2.0);
  auto up = [&](std::size_t robot) {
    std::vector<std::uint32_t> b = a;
    b[robot] = *wall.nearestUsable(wall.site(a[robot]).position + Eigen::Vector3d(0, 0, 0.3), 0.05);
    return b;
  };
  EXPECT_TRUE(p.slackInFlight(a, up(0)));
  EXPECT_FALSE(p.slackInFlight(a, up(2)));
}

TEST(ClimbProblem, TheCoarseRouteGoesRoundASlabThroughItsGap) {
  const Scenario s = defaultScenario();
  const test::MaskedWall wall =
      slabWall(3.0, 4.5, 3.5, 5.5);  // slab from 3 to 4.5 m high, gap at x 3.5..5.5
  std::string why;
  const auto start = layoutStance(s, wall, 0.1, why);
  ASSERT_FALSE(start.empty()) << why;
  const ClimbProblem p(s, wall, marsTable(), start, 7.0);
  // Below the slab, far from the gap, the way round is longer than the height; at the gap
  // it is not much longer.
  const auto left = wall.nearestUsable({0.0, 0.0, 2.5}, 0.2);
  const auto below_gap = wall.nearestUsable({4.5, 0.0, 2.5}, 0.2);
  ASSERT_TRUE(left && below_gap);
  const double height = p.startZ() + 7.0 - 2.5;
  EXPECT_GT(p.toGo(*left), height + 2.5);  // at least the way across to the gap
  EXPECT_LT(p.toGo(*below_gap), height + 1.0);
  // The search follows the route: it climbs past the slab, every robot through the gap.
  SearchOptions o;
  o.max_expansions = 50000;
  const SearchResult r = searchStances(s, wall, marsTable(), start, 7.0, o);
  ASSERT_TRUE(r.solved()) << r.reason;
  for (const SearchStep& step : r.path) {
    for (std::uint32_t site : step.stance) EXPECT_TRUE(wall.site(site).usable);
  }
}

TEST(StanceStateSpace, MeetsOmplsContract) {
  const Climb c(2.0);
  auto space = std::make_shared<ompl_climb::StanceStateSpace>(c.problem);
  space->setup();
  // Distances, symmetry, triangle inequality, copies, serialisation (interpolation of a
  // discrete space jumps, so OMPL's interpolation checks do not apply).
  EXPECT_NO_THROW(space->sanityChecks(1e-9, 1e-9,
                                      ob::StateSpace::STATESPACE_DISTANCE_DIFFERENT_STATES |
                                          ob::StateSpace::STATESPACE_DISTANCE_SYMMETRIC |
                                          ob::StateSpace::STATESPACE_DISTANCE_BOUND |
                                          ob::StateSpace::STATESPACE_TRIANGLE_INEQUALITY |
                                          ob::StateSpace::STATESPACE_SERIALIZATION));
  // Samples are stances of the start's shape on usable sites.
  ompl_climb::StanceSampler sampler(space.get());
  ob::ScopedState<> s(space);
  for (int k = 0; k < 50; ++k) {
    sampler.sampleUniform(s.get());
    for (std::uint32_t site : space->stance(s.get())) EXPECT_TRUE(c.sites.site(site).usable);
  }
}

TEST(ClimbObjectives, CostTheHopsByTheTableAndMixByWeight) {
  const Climb c(2.0);
  ompl_climb::ClimbSetup setup(c.problem);
  const auto si = setup.simpleSetup().getSpaceInformation();
  const auto* space = si->getStateSpace()->as<ompl_climb::StanceStateSpace>();
  ob::ScopedState<> a(si->getStateSpace()), b(si->getStateSpace());
  space->set(a.get(), c.problem->start());
  std::vector<std::uint32_t> next = c.problem->start();
  const Eigen::Vector3d p = c.sites.site(next[3]).position;
  next[3] = *c.sites.nearestUsable(p + Eigen::Vector3d(0.3, 0.0, 1.0), 0.05);
  space->set(b.get(), next);
  const HopCost cost = *c.problem->hop(c.problem->start()[3], next[3]);

  const auto prop = ompl_climb::makeClimbObjective(si, {1.0, 0.0, 0.0});
  const auto time = ompl_climb::makeClimbObjective(si, {0.0, 1.0, 0.0});
  const auto mix = ompl_climb::makeClimbObjective(si, {2.0, 0.5, 0.0});
  EXPECT_DOUBLE_EQ(prop->motionCost(a.get(), b.get()).value(), cost.propellant);
  EXPECT_DOUBLE_EQ(time->motionCost(a.get(), b.get()).value(), cost.flight_time);
  EXPECT_NEAR(mix->motionCost(a.get(), b.get()).value(),
              2.0 * cost.propellant + 0.5 * cost.flight_time, 1e-12);
  EXPECT_DOUBLE_EQ(prop->stateCost(a.get()).value(), 0.0);
  // The weights come back out of the objective the planner is given.
  const auto w = ompl_climb::weightsOf(*mix);
  ASSERT_TRUE(w);
  EXPECT_DOUBLE_EQ(w->propellant, 2.0);
  EXPECT_DOUBLE_EQ(w->time, 0.5);
  EXPECT_FALSE(ompl_climb::weightsOf(ob::PathLengthOptimizationObjective(si)));
  // A hop out of reach is not a motion: infinite cost.
  std::vector<std::uint32_t> far = c.problem->start();
  far[3] = *c.sites.nearestUsable(p + Eigen::Vector3d(0.0, 0.0, 4.0), 0.05);
  space->set(b.get(), far);
  EXPECT_FALSE(prop->isFinite(prop->motionCost(a.get(), b.get())));
  EXPECT_FALSE(si->checkMotion(a.get(), b.get()));
}

TEST(ClimbObjectives, TheCostToGoNeverExceedsTheCostOfTheBestClimb) {
  // Plain A* (weight 1, one segment) finds the least propellant within its moves; the
  // heuristic at each stance of its path must not exceed the propellant still spent.
  const Climb c(1.0);
  ompl_climb::ClimbSetup setup(c.problem);
  auto planner =
      std::make_shared<ompl_climb::StanceSearchPlanner>(setup.simpleSetup().getSpaceInformation());
  planner->setHeuristicWeight(1.0);
  planner->setHorizon(0.0);
  planner->setMaxExpansions(300000);
  setup.simpleSetup().setPlanner(planner);
  ASSERT_EQ(setup.simpleSetup().solve(60.0), ob::PlannerStatus::EXACT_SOLUTION)
      << planner->lastReason();
  const auto steps = setup.solutionSteps();
  ASSERT_GE(steps.size(), 2U);
  std::vector<double> spent(steps.size(), 0.0);  // propellant from step k to the end
  for (std::size_t k = steps.size() - 1; k-- > 0;) {
    double hop = 0.0;
    for (int r : steps[k + 1].robots) {
      const auto rs = static_cast<std::size_t>(r);
      hop += c.problem->hop(steps[k].stance[rs], steps[k + 1].stance[rs])->propellant;
    }
    spent[k] = spent[k + 1] + hop;
  }
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_LE(c.problem->heuristic(steps[k].stance), spent[k] + 1e-12) << k;
  }
}

TEST(ClimbPlanners, OmplsControlPlannersClimbAShortWallOnTheSameProblem) {
  for (const std::string name : {"rrt", "kpiece"}) {
    const Climb c(0.8);
    SearchOptions o;
    o.planner = name;
    o.time_limit = 20.0;
    std::string why;
    const SearchResult r =
        searchStances(c.scenario, c.sites, marsTable(), c.problem->start(), 0.8, o);
    ASSERT_TRUE(r.solved()) << name << ": " << r.reason;
    EXPECT_EQ(r.planner, name);
    // Every step is one robot's allowed hop into a valid stance.
    const StanceChecker check(c.scenario, c.sites);
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      ASSERT_EQ(r.path[k].robots.size(), 1U) << name;
      EXPECT_TRUE(check.check(r.path[k].stance, 3.0, 0).valid()) << name;
      const auto rs = static_cast<std::size_t>(r.path[k].robots[0]);
      EXPECT_TRUE(c.problem->hop(r.path[k - 1].stance[rs], r.path[k].stance[rs])) << name;
    }
    EXPECT_GE(r.best_height, 0.8 - 1e-9) << name;
  }
}

TEST(ClimbPlanners, TheSameSeedGivesTheSamePath) {
  // RRT samples hops: two searches with one seed take the same hops, whatever ran before.
  const Climb c(0.8);
  SearchOptions o;
  o.planner = "rrt";
  o.time_limit = 20.0;
  o.seed = 7;
  auto path = [&] {
    const SearchResult r =
        searchStances(c.scenario, c.sites, marsTable(), c.problem->start(), 0.8, o);
    EXPECT_TRUE(r.solved()) << r.reason;
    std::vector<std::vector<std::uint32_t>> stances;
    for (const SearchStep& step : r.path) stances.push_back(step.stance);
    return stances;
  };
  const auto first = path();
  o.seed = 8;
  (void)path();  // another seed between the two
  o.seed = 7;
  EXPECT_EQ(path(), first);
}

TEST(ClimbPlanners, TwoRobotsHopTogetherWhenAsked) {
  const Climb c(2.0);
  SearchOptions o;
  o.rules.hop_at_once = 2;
  const SearchResult r =
      searchStances(c.scenario, c.sites, marsTable(), c.problem->start(), 2.0, o);
  ASSERT_TRUE(r.solved()) << r.reason;
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    EXPECT_LE(r.path[k].robots.size(), 2U);
    EXPECT_EQ(r.path[k].costs.size(), r.path[k].robots.size());
  }
  const PlanResult plan =
      planFromSearch(c.scenario, c.sites, r, 2.0, "stance-search", "propellant");
  ASSERT_TRUE(plan.solved()) << plan.reason;
  // Hops of one step start together.
  bool together = false;
  for (std::size_t h = 1; h < plan.plan.hops.size(); ++h) {
    together = together || plan.plan.hops[h].start_time == plan.plan.hops[h - 1].start_time;
  }
  EXPECT_TRUE(together);
}

TEST(ClimbPlanners, UnknownPlannerNamesTheField) {
  const Climb c(1.0);
  ompl_climb::ClimbSetup setup(c.problem);
  try {
    (void)setup.makePlanner("prm");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("plan.planner"));
    EXPECT_THAT(e.what(), HasSubstr("prm"));
  }
}

TEST(ClimbPlanners, BenchmarkWritesALogPlannerArenaReads) {
  const Climb c(0.8);
  ompl_climb::ClimbSetup setup(c.problem);
  ompl::tools::Benchmark bench(setup.simpleSetup(), "flat wall 0.8 m");
  for (const std::string name : {"stance-search", "rrt"}) bench.addPlanner(setup.makePlanner(name));
  ompl::tools::Benchmark::Request req;
  req.maxTime = 5.0;
  req.runCount = 2;
  req.displayProgress = false;
  req.simplify = false;
  req.saveConsoleOutput = false;  // no <host>_<time>.console in the working directory
  bench.benchmark(req);
  const auto dir = std::filesystem::temp_directory_path() / "cliffhop_bench_test";
  std::filesystem::create_directories(dir);
  const auto log = dir / "climb.log";
  ASSERT_TRUE(bench.saveResultsToFile(log.c_str()));
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("StanceSearch"));
  EXPECT_THAT(text.str(), HasSubstr("control_RRT"));
  EXPECT_THAT(text.str(), HasSubstr("2 runs"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cliffhop::planner
