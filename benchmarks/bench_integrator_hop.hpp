#pragma once
// The problem of bench_integrator: one rocket hop, a 13-state rigid body (position, velocity,
// attitude quaternion, body angular velocity) under an attitude PD controller, thrust along
// body z for 1.04 s, then a coast to 1.5 s, in Mars's uniform gravity. Each solve integrates
// the two arcs (burn, coast) separately, as the hop models do, so that neither method has to
// step over the thrust cut-off.
//
// Shared by the translation units of the benchmark: the timed solves of each integrator are
// compiled in a unit of their own, bench_integrator_cliffhop.cpp and
// bench_integrator_odeint.cpp, and bench_integrator.cpp holds the rest (registration, the
// reference, the checks). GCC stops inlining in a unit once it has grown by a share of its
// size (--param inline-unit-growth): with everything in one file, whether the right-hand side
// was inlined into an integrator depended on the other integrator's code there (Odeint's time
// moved by 40 % with an unrelated change to ours), not on the integrator.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace cliffhop_bench {

constexpr int kN = 13;
using State = Eigen::Matrix<double, kN, 1>;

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

  // dx/dt for x = (p, v, q = (w, x, y, z), omega body); s and d hold 13 doubles.
  void derivative(const double* s, double* d) const {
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

// The same right-hand side never inlined into the integrator, as cliffhop's own models are
// (they live in other translation units): the cost of the calls is then the integrator's.
[[gnu::noinline]] inline void opaqueDerivative(const Hop& hop, const double* s, double* d) {
  hop.derivative(s, d);
}

// Launched tilted 8 degrees about x and 3 about y, with a small tumble.
inline State initialState() {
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

// The final state of the hop from a fixed-step RK4 with 37 500 steps, whose own error is
// below 1e-13 (bench_integrator.cpp).
const State& reference();

// Counters of one case: steps (accepted steps of both arcs), rhs (right-hand side calls), err
// (2-norm of the final-state error against reference()), and sim (CPU time per simulated
// second of the hop, the iteration time / 1.5 s).
inline void setCounters(benchmark::State& state, std::int64_t steps, std::int64_t rhs,
                        const State& x_final) {
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["err"] = (x_final - reference()).norm();
  state.counters["sim"] = benchmark::Counter(
      kHopEnd, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Our Dormand–Prince on the fixed-size State, two arcs, the right-hand side inlinable or not
// (bench_integrator_cliffhop.cpp).
void cliffhopHop(benchmark::State& state, double tol, bool opaque_rhs);

// Boost.Odeint's runge_kutta_dopri5 on std::array (its fastest state type), two arcs:
// through make_dense_output (as our integrator, it keeps the dense output of every step) or
// make_controlled. bench_integrator_odeint.cpp.
void odeintDense(benchmark::State& state, double tol, bool opaque_rhs);
void odeintControlled(benchmark::State& state, double tol);

}  // namespace cliffhop_bench
