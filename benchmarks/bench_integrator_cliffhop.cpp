// Our DOPRI5 on the hop of bench_integrator_hop.hpp, in a translation unit of its own (see
// there). Registered by bench_integrator.cpp.
#include <cstdint>

#include "bench_integrator_hop.hpp"
#include "cliffhop/dynamics/integrator.hpp"

namespace cliffhop_bench {
namespace {

namespace cd = cliffhop::dynamics;

// Two arcs; the integrator is kept across solves (its work vectors are reused).
template <bool kOpaque>
void cliffhopHop(benchmark::State& state, double tol) {
  cd::Dopri5<State> dopri(cd::DopriOptions{.rel_tol = tol, .abs_tol = tol});
  const State x0 = initialState();
  State x_final;
  std::int64_t steps = 0;
  std::int64_t rhs = 0;
  for (auto _ : state) {
    Hop hop;
    const auto f = [&hop](double, const State& s, State& d) {
      if constexpr (kOpaque) {
        opaqueDerivative(hop, s.data(), d.data());
      } else {
        hop.derivative(s.data(), d.data());
      }
    };
    const auto burn = dopri.integrate(f, 0.0, x0, kBurnEnd);
    hop.burning = false;
    const auto coast = dopri.integrate(f, kBurnEnd, burn.x, kHopEnd);
    x_final = coast.x;
    steps = burn.steps_accepted + coast.steps_accepted;
    rhs = burn.rhs_evaluations + coast.rhs_evaluations;
    benchmark::DoNotOptimize(x_final);
  }
  setCounters(state, steps, rhs, x_final);
}

}  // namespace

void cliffhopHop(benchmark::State& state, double tol, bool opaque_rhs) {
  if (opaque_rhs) {
    cliffhopHop<true>(state, tol);
  } else {
    cliffhopHop<false>(state, tol);
  }
}

}  // namespace cliffhop_bench
