// Boost.Odeint's runge_kutta_dopri5 on the hop of bench_integrator_hop.hpp, in a translation
// unit of its own (see there). Registered by bench_integrator.cpp. Odeint is a benchmark-only
// dependency: the library and the tests never include it.
#include <array>
#include <cstddef>
#include <cstdint>

#include <boost/numeric/odeint.hpp>

#include "bench_integrator_hop.hpp"

namespace cliffhop_bench {
namespace {

namespace odeint = boost::numeric::odeint;
using ArrayState = std::array<double, kN>;

// Two arcs with a fresh stepper from make() each, started with dt = 1 ms (Odeint has no
// initial step selection; ours spends one right-hand side call per arc on Hairer's).
template <bool kOpaque, class MakeStepper>
void odeintHop(benchmark::State& state, MakeStepper make) {
  const State s0 = initialState();
  State x_final;
  std::size_t steps = 0;
  std::size_t rhs = 0;
  for (auto _ : state) {
    rhs = 0;
    ArrayState x;
    for (int i = 0; i < kN; ++i) x[static_cast<std::size_t>(i)] = s0[i];
    Hop hop;
    const auto f = [&hop, &rhs](const ArrayState& s, ArrayState& d, double) {
      ++rhs;
      if constexpr (kOpaque) {
        opaqueDerivative(hop, s.data(), d.data());
      } else {
        hop.derivative(s.data(), d.data());
      }
    };
    steps = odeint::integrate_adaptive(make(), f, x, 0.0, kBurnEnd, 1e-3);
    hop.burning = false;
    steps += odeint::integrate_adaptive(make(), f, x, kBurnEnd, kHopEnd, 1e-3);
    for (int i = 0; i < kN; ++i) x_final[i] = x[static_cast<std::size_t>(i)];
    benchmark::DoNotOptimize(x_final);
  }
  setCounters(state, static_cast<std::int64_t>(steps), static_cast<std::int64_t>(rhs), x_final);
}

}  // namespace

void odeintDense(benchmark::State& state, double tol, bool opaque_rhs) {
  const auto make = [tol] {
    return odeint::make_dense_output(tol, tol, odeint::runge_kutta_dopri5<ArrayState>());
  };
  if (opaque_rhs) {
    odeintHop<true>(state, make);
  } else {
    odeintHop<false>(state, make);
  }
}

void odeintControlled(benchmark::State& state, double tol) {
  odeintHop<false>(state, [tol] {
    return odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<ArrayState>());
  });
}

}  // namespace cliffhop_bench
