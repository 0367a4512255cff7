// Whole-climb simulation (`cliffhop simulate`): a 40-hop fixed-gait plan of the paper's four
// robots up a flat Martian wall (12.5 m, about 60 s of climb) simulated in 6-DOF with the
// tethers; the counter sim_s_per_wall_s is simulated seconds per second of computing. Also
// with one failed grip (robot 1 on its 2nd hop: the fall, the hang and the Ipopt-solved hop
// back). Timed in real time: the rate is per wall-clock second.
#include <benchmark/benchmark.h>

#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/simulation/climb_simulation.hpp"

namespace {

using namespace cliffhop::planner;
using namespace cliffhop::simulation;

const Plan& fortyHops() {
  static const Plan plan = [] {
    Scenario s = defaultScenario();
    s.tethers.rest_length = 1.5;
    s.tethers.stiffness = 30.0;
    s.tethers.max_length = 3.0;
    const double spines = 30.0;
    const FlatWallSites sites(
        -0.5, 2.0, -0.2, 20.0, 0.01,
        cliffhop::formation::GripCapacity::isotropic(spines * s.microspines.capacity_mean,
                                                     s.microspines.pull_off_fraction));
    PlanResult r = planFixedGait(s, sites, 12.5);
    r.plan.wall_spines = spines;
    return r.plan;
  }();
  return plan;
}

void run(benchmark::State& state, const SimulationOptions& o) {
  const Plan& plan = fortyHops();
  if (plan.hops.size() != 40) state.SkipWithError("the plan does not have 40 hops");
  double sim_s = 0.0;
  std::int64_t steps = 0, segments = 0;
  for (auto _ : state) {
    const SimulationResult sim = simulateClimb(plan, o);
    if (!sim.succeeded) state.SkipWithError(sim.message.c_str());
    sim_s += sim.time;
    steps = sim.steps;
    segments = sim.segments;
    benchmark::DoNotOptimize(sim.height);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["hops"] = static_cast<double>(plan.hops.size());
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["segments"] = static_cast<double>(segments);
}

void BM_Simulate40Hops(benchmark::State& state) { run(state, {}); }
BENCHMARK(BM_Simulate40Hops)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Simulate40HopsOneFailedGrip(benchmark::State& state) {
  SimulationOptions o;
  o.fail_grips = {{1, 2}};
  run(state, o);
}
BENCHMARK(BM_Simulate40HopsOneFailedGrip)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
