// The inline integrator against Boost.Odeint on one rocket hop (bench_integrator_hop.hpp):
// time per simulated second and error, side by side, at equal error.
//
// The two tolerances do not mean the same: ours is Hairer's, the RMS over the components of
// err_i / (atol + rtol max(|x_i|, |x_new,i|)) <= 1; Odeint's is the largest component of
// err_i / (atol + rtol (|x_i| + h |dx_i/dt|)) <= 1, stricter, and on this hop its error is half
// ours at the same tolerance (err = 0.94-1.01 tol for ours, 0.46-0.49 tol for Odeint, tol from
// 8e-9 to 6e-11). So the cases come in pairs of equal error, ours at tol against Odeint at
// 2 tol (the err counters show how equal: within 1 % at 1e-9, ours 6 % larger at 6e-11), plus
// Odeint at ours' tolerance for reference. Each pair is run with the right-hand side defined
// inline in the file (Hop/: whether GCC inlines it into the integrator is then up to its
// growth limits) and never inlined (HopOpaqueRhs/: as cliffhop's models, which live in other
// translation units, so the time beyond the calls is the integrator's).
//
// Counters (see setCounters()): steps, rhs, err [2-norm of the final-state error], sim [CPU
// seconds per simulated second]. Odeint is a benchmark-only dependency: it is never included
// by the library or the tests, and here only by bench_integrator_odeint.cpp. The timed solves
// live in bench_integrator_cliffhop.cpp and bench_integrator_odeint.cpp (see
// bench_integrator_hop.hpp for why).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "bench_integrator_hop.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/integrator.hpp"

namespace cliffhop_bench {

const State& reference() {
  static const State ref = [] {
    Hop hop;
    const auto f = [&hop](double, const State& s, State& d) { hop.derivative(s.data(), d.data()); };
    cliffhop::dynamics::Rk4<State> rk4;
    const auto burn = rk4.integrate(f, 0.0, initialState(), kBurnEnd, kBurnEnd / 26000.0);
    hop.burning = false;
    return rk4.integrate(f, kBurnEnd, burn.x, kHopEnd, (kHopEnd - kBurnEnd) / 11500.0).x;
  }();
  return ref;
}

namespace {

namespace cd = cliffhop::dynamics;

// Our DOPRI5 on a state type S at tol, two arcs: the final state, steps and rhs calls.
template <class S>
struct TwoArcs {
  cd::Dopri5<S> dopri;
  S x;
  std::int64_t steps{0};
  std::int64_t rhs{0};

  explicit TwoArcs(double tol) : dopri(cd::DopriOptions{.rel_tol = tol, .abs_tol = tol}) {}

  void run(const S& x0) {
    Hop hop;
    const auto f = [&hop](double, const S& s, S& d) { hop.derivative(s.data(), d.data()); };
    const auto burn = dopri.integrate(f, 0.0, x0, kBurnEnd);
    hop.burning = false;
    const auto coast = dopri.integrate(f, kBurnEnd, burn.x, kHopEnd);
    x = coast.x;
    steps = burn.steps_accepted + coast.steps_accepted;
    rhs = burn.rhs_evaluations + coast.rhs_evaluations;
  }
};

// A dynamic-size state (heap vectors, sized once per solve).
void dynamicState(benchmark::State& state, double tol) {
  TwoArcs<Eigen::VectorXd> solve(tol);
  const Eigen::VectorXd x0 = initialState();
  for (auto _ : state) {
    solve.run(x0);
    benchmark::DoNotOptimize(solve.x);
  }
  setCounters(state, solve.steps, solve.rhs, State(solve.x));
}

// Sanity of the reference: our DOPRI5 at a tolerance far below the errors measured above.
void referenceCrossCheck(benchmark::State& state) {
  TwoArcs<State> solve(1e-14);
  const State x0 = initialState();
  for (auto _ : state) {
    solve.run(x0);
    benchmark::DoNotOptimize(solve.x);
  }
  state.counters["steps"] = static_cast<double>(solve.steps);
  state.counters["err"] = (solve.x - reference()).norm();
}

std::string tolName(double tol) { return "tol" + cliffhop::formatNumber(tol); }

// Registered in this order, so that each pair of equal error is printed together.
void registerAll() {
  const auto add = [](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->Unit(benchmark::kMicrosecond);
  };
  // Ours at tol, Odeint at 2 tol: equal error.
  for (const double tol : {4e-9, 1e-9, 2.5e-10, 6.25e-11}) {
    add("Hop/Cliffhop/" + tolName(tol), [tol](benchmark::State& s) { cliffhopHop(s, tol, false); });
    add("Hop/OdeintDense/" + tolName(2.0 * tol),
        [tol](benchmark::State& s) { odeintDense(s, 2.0 * tol, false); });
  }
  add("Hop/OdeintControlled/" + tolName(2e-9),
      [](benchmark::State& s) { odeintControlled(s, 2e-9); });
  // Odeint at ours' tolerance: twice as accurate, so not a comparison of speed.
  for (const double tol : {1e-9, 1e-10}) {
    add("HopSameTol/OdeintDense/" + tolName(tol),
        [tol](benchmark::State& s) { odeintDense(s, tol, false); });
  }
  // The right-hand side not inlined, equal error.
  for (const double tol : {4e-9, 1e-9, 2.5e-10, 6.25e-11}) {
    add("HopOpaqueRhs/Cliffhop/" + tolName(tol),
        [tol](benchmark::State& s) { cliffhopHop(s, tol, true); });
    add("HopOpaqueRhs/OdeintDense/" + tolName(2.0 * tol),
        [tol](benchmark::State& s) { odeintDense(s, 2.0 * tol, true); });
  }
  add("HopDynamicState/Cliffhop/" + tolName(1e-9),
      [](benchmark::State& s) { dynamicState(s, 1e-9); });
  add("ReferenceCrossCheck", referenceCrossCheck);
}

}  // namespace
}  // namespace cliffhop_bench

int main(int argc, char** argv) {
  cliffhop_bench::registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
