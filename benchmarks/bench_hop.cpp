// Hop optimisation: Ipopt's collocation against NLopt's shooting on the same hops, time per
// solve and propellant against the closed-form burn-coast (the target: a 1.27 m Mars hop
// in at most 10 ms median, within 0.5 % of the closed form).
//
// The benchmarks come in groups of one hop each, in this order, so that the table reads side by
// side:
//   BM_IpoptMars127       Ipopt, the default: warm start from the rocket-equation guess
//   BM_IpoptMars127Cold   Ipopt, cold start (Ipopt's default barrier; the same formulation)
//   BM_NloptMars127       NLopt SLSQP shooting, the cross-check
// and the same three for a slanted hop (0.8 m across, 1.27 m up). Counters: propellant_g,
// iterations (Ipopt: iterations of every solve made; NLopt: evaluations), optimal (1 when the
// status is optimal), and error_vs_closed_form_pct (straight up) or vs_ipopt_pct (the
// difference from Ipopt's default answer on the same hop).
#include <benchmark/benchmark.h>

#include "cliffhop/hop/burn_coast.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/hop/hop_replay.hpp"
#include "cliffhop/hop/hop_shooting.hpp"

namespace {

using namespace cliffhop::hop;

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

HopSolution ipoptWarm(const HopRequest& r) { return optimizeHop(r); }

HopSolution ipoptCold(const HopRequest& r) {
  HopOptimizerOptions o;
  o.warm_start = false;
  return optimizeHop(r, o);
}

HopSolution nlopt(const HopRequest& r) { return optimizeHopShooting(r); }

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
  } else {
    state.counters["vs_ipopt_pct"] = 100.0 * (s.propellant / ipoptWarm(req).propellant - 1.0);
  }
}

void BM_IpoptMars127(benchmark::State& st) { runHop(st, ipoptWarm, 0.0, 1.27); }
void BM_IpoptMars127Cold(benchmark::State& st) { runHop(st, ipoptCold, 0.0, 1.27); }
void BM_NloptMars127(benchmark::State& st) { runHop(st, nlopt, 0.0, 1.27); }
void BM_IpoptMarsSlanted(benchmark::State& st) { runHop(st, ipoptWarm, 0.8, 1.27); }
void BM_IpoptMarsSlantedCold(benchmark::State& st) { runHop(st, ipoptCold, 0.8, 1.27); }
void BM_NloptMarsSlanted(benchmark::State& st) { runHop(st, nlopt, 0.8, 1.27); }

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

// Five repetitions, aggregates only: the machine is shared, read the medians.
void repeated(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
}

BENCHMARK(BM_IpoptMars127)->Apply(repeated);
BENCHMARK(BM_IpoptMars127Cold)->Apply(repeated);
BENCHMARK(BM_NloptMars127)->Apply(repeated);
BENCHMARK(BM_IpoptMarsSlanted)->Apply(repeated);
BENCHMARK(BM_IpoptMarsSlantedCold)->Apply(repeated);
BENCHMARK(BM_NloptMarsSlanted)->Apply(repeated);
BENCHMARK(BM_ReplayMars127)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
