// The inline integrator against Boost.Odeint on one rocket hop: a 13-state rigid body
// (position, velocity, attitude quaternion, body angular velocity) under an attitude PD
// controller, thrust along body z for 1.04 s, then a coast to 1.5 s, in Mars's uniform
// gravity. Each solve integrates the two arcs (burn, coast) separately, as the hop models do,
// so that neither method has to step over the thrust cut-off.
//
// Counters: steps (accepted steps of both arcs), rhs (right-hand side calls), err (2-norm of
// the final-state error against a fixed-step RK4 reference with 37 500 steps, whose own
// error is below 1e-13).
//
// Odeint is a benchmark-only dependency: it is never included by the library or the tests.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>
#include <boost/numeric/odeint.hpp>

#include "cliffhop/dynamics/integrator.hpp"

namespace {

namespace cd = cliffhop::dynamics;
namespace odeint = boost::numeric::odeint;

constexpr int kN = 13;
using State = Eigen::Matrix<double, kN, 1>;
using ArrayState = std::array<double, kN>;

constexpr double kGravity = 3.71;  // Mars [m/s^2]
constexpr double kBurnEnd = 1.04;  // [s]
constexpr double kHopEnd = 1.5;    // [s]

// A 20 kg robot, 120 N of thrust along body z, inertia of a 0.5 m sphere-like body and a PD
// attitude controller towards upright (natural frequency ~3 rad/s, damping ~0.7).
struct Hop {
  double accel{6.0};  // thrust / mass [m/s^2] while the burn is on
  double ixx{0.6};
  double iyy{0.6};
  double izz{0.5};  // [kg m^2]
  double kp{5.0};   // [N m / rad]
  double kd{2.5};   // [N m s / rad]
  bool burning{true};

  // dx/dt for x = (p, v, q = (w, x, y, z), omega body); any indexable state.
  template <class S>
  void operator()(const S& s, S& d) const {
    const double qw = s[6], qx = s[7], qy = s[8], qz = s[9];
    const double wx = s[10], wy = s[11], wz = s[12];
    d[0] = s[3];
    d[1] = s[4];
    d[2] = s[5];
    const double a = burning ? accel : 0.0;
    d[3] = a * 2.0 * (qx * qz + qw * qy);
    d[4] = a * 2.0 * (qy * qz - qw * qx);
    d[5] = a * (1.0 - 2.0 * (qx * qx + qy * qy)) - kGravity;
    d[6] = -0.5 * (qx * wx + qy * wy + qz * wz);
    d[7] = 0.5 * (qw * wx + qy * wz - qz * wy);
    d[8] = 0.5 * (qw * wy + qz * wx - qx * wz);
    d[9] = 0.5 * (qw * wz + qx * wy - qy * wx);
    // PD torque on the attitude error 2 q_w q_vec (the rotation vector for small errors).
    const double tx = -kp * 2.0 * qw * qx - kd * wx;
    const double ty = -kp * 2.0 * qw * qy - kd * wy;
    const double tz = -kp * 2.0 * qw * qz - kd * wz;
    // Euler's equations: I w' = tau - w x I w.
    d[10] = (tx - (izz - iyy) * wy * wz) / ixx;
    d[11] = (ty - (ixx - izz) * wz * wx) / iyy;
    d[12] = (tz - (iyy - ixx) * wx * wy) / izz;
  }
};

State initialState() {
  // Launched tilted 8 degrees about x and 3 about y, with a small tumble.
  const double ax = 8.0 * M_PI / 180.0;
  const double ay = 3.0 * M_PI / 180.0;
  const Eigen::Vector4d qx{std::cos(ax / 2), std::sin(ax / 2), 0.0, 0.0};
  const Eigen::Vector4d qy{std::cos(ay / 2), 0.0, std::sin(ay / 2), 0.0};
  // q = qx * qy (Hamilton product).
  const Eigen::Vector4d q{qx[0] * qy[0], qx[1] * qy[0], qx[0] * qy[2], qx[1] * qy[2]};
  State s;
  s << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, q[0], q[1], q[2], q[3], 0.3, -0.2, 0.1;
  return s;
}

// Our DOPRI5, two arcs.
struct CliffhopSolve {
  cd::Dopri5<State> dopri;
  State x;
  std::int64_t steps{0};
  std::int64_t rhs{0};

  explicit CliffhopSolve(double tol) : dopri(cd::DopriOptions{.rel_tol = tol, .abs_tol = tol}) {}

  void run() {
    Hop hop;
    const auto f = [&hop](double, const State& s, State& d) { hop(s, d); };
    auto burn = dopri.integrate(f, 0.0, initialState(), kBurnEnd);
    hop.burning = false;
    auto coast = dopri.integrate(f, kBurnEnd, burn.x, kHopEnd);
    x = coast.x;
    steps = burn.steps_accepted + coast.steps_accepted;
    rhs = burn.rhs_evaluations + coast.rhs_evaluations;
  }
};

State reference() {
  static const State ref = [] {
    Hop hop;
    const auto f = [&hop](double, const State& s, State& d) { hop(s, d); };
    cd::Rk4<State> rk4;
    const auto burn = rk4.integrate(f, 0.0, initialState(), kBurnEnd, kBurnEnd / 26000.0);
    hop.burning = false;
    return rk4.integrate(f, kBurnEnd, burn.x, kHopEnd, (kHopEnd - kBurnEnd) / 11500.0).x;
  }();
  return ref;
}

void BM_CliffhopDopri5(benchmark::State& state, double tol) {
  CliffhopSolve solve(tol);
  for (auto _ : state) {
    solve.run();
    benchmark::DoNotOptimize(solve.x);
  }
  state.counters["steps"] = static_cast<double>(solve.steps);
  state.counters["rhs"] = static_cast<double>(solve.rhs);
  state.counters["err"] = (solve.x - reference()).norm();
}
BENCHMARK_CAPTURE(BM_CliffhopDopri5, tol1e9, 1e-9)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CliffhopDopri5, tol5e10, 5e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CliffhopDopri5, tol3e10, 3e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CliffhopDopri5, tol1e10, 1e-10)->Unit(benchmark::kMicrosecond);

// The same hop with a dynamic-size state (heap vectors, sized once per solve).
void BM_CliffhopDopri5Dynamic(benchmark::State& state) {
  cd::Dopri5<Eigen::VectorXd> dopri(cd::DopriOptions{.rel_tol = 1e-9, .abs_tol = 1e-9});
  Eigen::VectorXd x;
  const Eigen::VectorXd x0 = initialState();
  for (auto _ : state) {
    Hop hop;
    const auto f = [&hop](double, const Eigen::VectorXd& s, Eigen::VectorXd& d) { hop(s, d); };
    const auto burn = dopri.integrate(f, 0.0, x0, kBurnEnd);
    hop.burning = false;
    x = dopri.integrate(f, kBurnEnd, burn.x, kHopEnd).x;
    benchmark::DoNotOptimize(x);
  }
  state.counters["err"] = (x - reference()).norm();
}
BENCHMARK(BM_CliffhopDopri5Dynamic)->Unit(benchmark::kMicrosecond);

// Odeint's runge_kutta_dopri5 on std::array (its fastest state type), two arcs.
template <class MakeStepper>
void odeintHop(benchmark::State& state, MakeStepper make) {
  State x_final;
  std::size_t steps = 0;
  std::size_t rhs = 0;
  for (auto _ : state) {
    rhs = 0;
    const State s0 = initialState();
    ArrayState x;
    for (int i = 0; i < kN; ++i) x[static_cast<std::size_t>(i)] = s0[i];
    Hop hop;
    const auto f = [&hop, &rhs](const ArrayState& s, ArrayState& d, double) {
      ++rhs;
      hop(s, d);
    };
    steps = odeint::integrate_adaptive(make(), f, x, 0.0, kBurnEnd, 1e-3);
    hop.burning = false;
    steps += odeint::integrate_adaptive(make(), f, x, kBurnEnd, kHopEnd, 1e-3);
    for (int i = 0; i < kN; ++i) x_final[i] = x[static_cast<std::size_t>(i)];
    benchmark::DoNotOptimize(x_final);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["err"] = (x_final - reference()).norm();
}

void BM_OdeintDopri5Controlled(benchmark::State& state, double tol) {
  odeintHop(state, [tol] {
    return odeint::make_controlled(tol, tol, odeint::runge_kutta_dopri5<ArrayState>());
  });
}
BENCHMARK_CAPTURE(BM_OdeintDopri5Controlled, tol1e9, 1e-9)->Unit(benchmark::kMicrosecond);

void BM_OdeintDopri5Dense(benchmark::State& state, double tol) {
  odeintHop(state, [tol] {
    return odeint::make_dense_output(tol, tol, odeint::runge_kutta_dopri5<ArrayState>());
  });
}
BENCHMARK_CAPTURE(BM_OdeintDopri5Dense, tol1e9, 1e-9)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OdeintDopri5Dense, tol3e10, 3e-10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OdeintDopri5Dense, tol1e10, 1e-10)->Unit(benchmark::kMicrosecond);

// Sanity of the reference: our DOPRI5 at a tolerance far below the errors measured above.
void BM_ReferenceCrossCheck(benchmark::State& state) {
  CliffhopSolve solve(1e-14);
  for (auto _ : state) {
    solve.run();
    benchmark::DoNotOptimize(solve.x);
  }
  state.counters["steps"] = static_cast<double>(solve.steps);
  state.counters["err"] = (solve.x - reference()).norm();
}
BENCHMARK(BM_ReferenceCrossCheck)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
