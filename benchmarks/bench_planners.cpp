// The planners on the same climbs, compared with ompl::tools::Benchmark: our stance search (an
// ompl::base::Planner) and OMPL's control planners (RRT, KPIECE1, SST, EST, PDST) with a hop as
// the control. Writes one Benchmark .log per climb into --out (default build/planner-arena),
// which ompl_benchmark_statistics (Debian's ompl-demos) turns into a Planner Arena database,
// and prints one table: per climb and planner, the share of runs that reached the goal, the
// median planning time, the median hops of the solution, the height it reached and the median
// cost of the solution under the problem's objective (propellant [kg]; logged per run as
// "solution cost REAL").
//
//   bench_planners [--quick] [--out DIR] [--runs N] [--time S]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <ompl/control/PathControl.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "cliffhop/planner/climb_problem.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/ompl/climb_setup.hpp"
#include "cliffhop/planner/start_stance.hpp"
#include "cliffhop/planner/terrain_sites.hpp"
#include "cliffhop/terrain/cliff.hpp"

namespace {

using namespace cliffhop;
namespace ot = ompl::tools;

struct Climb {
  std::string name;
  std::unique_ptr<planner::SiteSource> sites;
  double goal{1.0};
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::filesystem::path out = "build/planner-arena";
  int runs = 5;
  double seconds = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      quick = true;
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (a == "--time" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else {
      std::cerr << "usage: bench_planners [--quick] [--out DIR] [--runs N] [--time S]\n";
      return 2;
    }
  }
  if (quick) {
    runs = std::min(runs, 2);
    seconds = std::min(seconds, 2.0);
  }
  std::filesystem::create_directories(out);
  const planner::Scenario s = planner::defaultScenario();
  hop::HopLimits limits;
  limits.touchdown_speed_max = s.microspines.touchdown_speed_max;
  std::cerr << "bench_planners: tabulating hops (NLopt) ...\n";
  const planner::HopCostModel table(s.robot, dynamics::GravityField::of(s.body), limits);

  std::vector<Climb> climbs;
  const auto wall = [&](double goal) {
    return std::make_unique<planner::FlatWallSites>(
        planner::flatWallFor(s, 30.0, goal + 3.0, 0.05));
  };
  climbs.push_back({"flat wall 1.5 m", wall(1.5), 1.5});
  climbs.push_back({"flat wall 5 m", wall(5.0), 5.0});
  {
    terrain::CliffParams cp;
    cp.width_m = 20.0;
    cp.height_m = 30.0;
    std::cerr << "bench_planners: generating a 20 m x 30 m cliff ...\n";
    auto t = std::make_shared<const terrain::Terrain>(terrain::generateCliff(cp, s.microspines));
    climbs.push_back({"cliff 3 m",
                      std::make_unique<planner::TerrainSites>(t, s.robot.mass, s.robot.radius(),
                                                              s.body.surface_gravity),
                      3.0});
  }

  std::printf("%-16s %-14s %7s %10s %6s %9s %10s\n", "climb", "planner", "solved", "time [s]",
              "hops", "height", "cost");
  for (const Climb& c : climbs) {
    std::string why;
    const auto start = planner::layoutStance(s, *c.sites, 0.35, why);
    if (start.empty()) {
      std::cerr << c.name << ": " << why << "\n";
      return 1;
    }
    auto problem = std::make_shared<const planner::ClimbProblem>(s, *c.sites, table, start, c.goal);
    planner::ompl_climb::ClimbSetup setup(problem);
    ot::Benchmark bench(setup.simpleSetup(), c.name);
    // The cost of each solution under the problem's objective (the climb's propellant [kg] by
    // default), which the Benchmark does not log for control planners: "solution cost REAL".
    bench.setPostRunEvent(
        [&setup](const ompl::base::PlannerPtr&, ot::Benchmark::RunProperties& run) {
          const auto& pdef = setup.simpleSetup().getProblemDefinition();
          if (!pdef->hasExactSolution()) return;
          const auto path = pdef->getSolutionPath();
          const auto& objective = pdef->getOptimizationObjective();
          if (!path || !objective) return;
          // OMPL 1.5's PathControl::cost() gives the objective's identity cost whatever the path;
          // the geometric view of the same states sums the motion costs (the hops' propellant).
          const auto* control = dynamic_cast<const ompl::control::PathControl*>(path.get());
          const double cost = control != nullptr ? control->asGeometric().cost(objective).value()
                                                 : path->cost(objective).value();
          run["solution cost REAL"] = std::to_string(cost);
        });
    for (const std::string& name : planner::ompl_climb::plannerNames()) {
      bench.addPlanner(setup.makePlanner(name));
    }
    ot::Benchmark::Request req;
    req.maxTime = seconds;
    req.maxMem = 4096.0;
    req.runCount = static_cast<unsigned int>(runs);
    req.displayProgress = false;
    req.simplify = false;
    req.saveConsoleOutput = false;  // no <host>_<time>.console in the working directory
    std::cerr << "bench_planners: " << c.name << ", " << runs << " runs of "
              << planner::ompl_climb::plannerNames().size() << " planners, " << seconds
              << " s each ...\n";
    bench.benchmark(req);
    std::string file = c.name;
    std::replace(file.begin(), file.end(), ' ', '_');
    const std::filesystem::path log = out / (file + ".log");
    if (!bench.saveResultsToFile(log.c_str())) {
      std::cerr << "cannot write " << log << "\n";
      return 1;
    }
    const ot::Benchmark::CompleteExperiment& exp = bench.getRecordedExperimentData();
    for (const auto& p : exp.planners) {
      int solved = 0;
      std::vector<double> time, hops, cost;
      for (const auto& run : p.runs) {
        const auto ex = run.find("status ENUM");
        const bool exact = ex != run.end() &&
                           ex->second == std::to_string(ompl::base::PlannerStatus::EXACT_SOLUTION);
        solved += exact;
        if (auto t = run.find("time REAL"); t != run.end()) time.push_back(std::stod(t->second));
        if (auto h = run.find("solution segments INTEGER"); h != run.end() && exact)
          hops.push_back(std::stod(h->second));
        if (auto k = run.find("solution cost REAL"); k != run.end() && exact)
          cost.push_back(std::stod(k->second));
      }
      std::printf("%-16s %-14s %6.0f%% %10.3f %6.0f %9s %10.4g\n", c.name.c_str(), p.name.c_str(),
                  100.0 * solved / static_cast<double>(std::max<std::size_t>(p.runs.size(), 1)),
                  median(time), median(hops), solved ? "goal" : "-", median(cost));
    }
    std::cerr << "bench_planners: wrote " << log.string() << "\n";
  }
  return 0;
}
