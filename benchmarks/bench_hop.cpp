// Hop optimisation: Ipopt's collocation against NLopt's shooting on the same hops, time per
// solve and propellant against the closed-form burn-coast (issue 4's target: a 1.27 m Mars hop
// in at most 10 ms median, within 0.5 % of the closed form).
#include <benchmark/benchmark.h>

#include "cliffhop/dynamics/burn_coast.hpp"
#include "cliffhop/dynamics/hop_optimizer.hpp"
#include "cliffhop/dynamics/hop_replay.hpp"
#include "cliffhop/dynamics/hop_shooting.hpp"

namespace {

using namespace cliffhop::dynamics;

HopRequest marsHop(double across, double rise) {
  HopRequest r;
  r.start_W = Eigen::Vector3d(0, r.robot.radius(), 0);
  r.target_W = Eigen::Vector3d(across, r.robot.radius(), rise);
  return r;
}

double closedForm(const HopRequest& r, double rise) {
  return burnCoastForRise(r.takeoffMass(), r.robot.thruster.thrust_max, r.robot.thruster.isp,
                          r.gravity.surfaceGravity(), rise)
      ->propellant;
}

template <class Solve>
void runHop(benchmark::State& state, Solve solve, double across, double rise) {
  const HopRequest req = marsHop(across, rise);
  HopSolution s;
  for (auto _ : state) {
    s = solve(req);
    benchmark::DoNotOptimize(s);
  }
  state.counters["propellant_g"] = s.propellant * 1000.0;
  state.counters["iterations"] = s.iterations;
  state.counters["optimal"] = s.status == HopStatus::kOptimal ? 1 : 0;
  if (across == 0.0) {
    state.counters["error_vs_closed_form_pct"] =
        100.0 * (s.propellant / closedForm(req, rise) - 1.0);
  }
}

void BM_IpoptMars127(benchmark::State& st) {
  runHop(
      st, [](const HopRequest& r) { return optimizeHop(r); }, 0.0, 1.27);
}
void BM_NloptMars127(benchmark::State& st) {
  runHop(
      st, [](const HopRequest& r) { return optimizeHopShooting(r); }, 0.0, 1.27);
}
void BM_IpoptMarsSlanted(benchmark::State& st) {
  runHop(
      st, [](const HopRequest& r) { return optimizeHop(r); }, 0.8, 1.27);
}
void BM_NloptMarsSlanted(benchmark::State& st) {
  runHop(
      st, [](const HopRequest& r) { return optimizeHopShooting(r); }, 0.8, 1.27);
}
void BM_ReplayMars127(benchmark::State& st) {
  const HopRequest req = marsHop(0.0, 1.27);
  const HopSolution sol = optimizeHop(req);
  HopReplay rep;
  for (auto _ : st) {
    rep = replayHop(sol, req);
    benchmark::DoNotOptimize(rep);
  }
  st.counters["landing_error_mm"] = rep.landing_error * 1000.0;
  st.counters["steps"] = static_cast<double>(rep.steps);
}

BENCHMARK(BM_IpoptMars127)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_NloptMars127)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_IpoptMarsSlanted)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_NloptMarsSlanted)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ReplayMars127)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
