#include "cliffhop/dynamics/integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::dynamics {
namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;
using Vec2 = Eigen::Vector2d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// --- Problems with closed-form solutions ------------------------------------------------

// x' = -x + sin t, x(0) = x0: x(t) = (x0 + 1/2) e^-t + (sin t - cos t) / 2.
void forcedDecay(double t, const Vec1& x, Vec1& dxdt) { dxdt[0] = -x[0] + std::sin(t); }
double forcedDecayExact(double x0, double t) {
  return (x0 + 0.5) * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t));
}

// Harmonic oscillator x'' = -w^2 x as (x, v); from (1, 0): x = cos wt, v = -w sin wt.
constexpr double kOmega = 2.0;  // [rad/s]
template <class State>
void oscillator(double /*t*/, const State& x, State& dxdt) {
  dxdt[0] = x[1];
  dxdt[1] = -kOmega * kOmega * x[0];
}
Vec2 oscillatorExact(double t) { return {std::cos(kOmega * t), -kOmega * std::sin(kOmega * t)}; }

// Mars surface gravity [m/s^2] for ballistic arcs.
constexpr double kG = 3.71;
// Ballistic flight (x, z, vx, vz) in uniform gravity -g z.
void ballistic(double /*t*/, const Vec4& s, Vec4& dsdt) { dsdt << s[2], s[3], 0.0, -kG; }

// Two-body problem (position, velocity) in inverse-square gravity of Phobos.
constexpr double kGmPhobos = 7.087e5;  // [m^3/s^2]
void kepler(double /*t*/, const Vec6& s, Vec6& dsdt) {
  const Eigen::Vector3d r = s.head<3>();
  const double rn = r.norm();
  dsdt.head<3>() = s.tail<3>();
  dsdt.tail<3>() = -kGmPhobos / (rn * rn * rn) * r;
}
double keplerEnergy(const Vec6& s) {  // specific orbital energy [J/kg]
  return 0.5 * s.tail<3>().squaredNorm() - kGmPhobos / s.head<3>().norm();
}
Eigen::Vector3d keplerAngularMomentum(const Vec6& s) {  // specific [m^2/s]
  return s.head<3>().cross(s.tail<3>());
}

// Least-squares slope of log(err) against log(h).
double logLogSlope(const std::vector<double>& h, const std::vector<double>& err) {
  const auto n = static_cast<double>(h.size());
  double sx = 0.0;
  double sy = 0.0;
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double lx = std::log(h[i]);
    const double ly = std::log(err[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// A loose-tolerance, constant-step configuration of the adaptive integrator: every step of
// size h is accepted, so its dense output can be studied at a chosen step size.
DopriOptions constantStep(double h) {
  DopriOptions o;
  o.rel_tol = 1e3;
  o.abs_tol = 1e3;
  o.h_init = h;
  o.h_max = h;
  return o;
}

// --- Convergence orders ------------------------------------------------------------------

TEST(Rk4, ConvergesAtFourthOrderOnForcedDecay) {
  // Global error of a p-th order method is C h^p: the log-log slope over halvings is p.
  const double x0 = 2.0;
  const double t_end = 5.0;
  std::vector<double> hs;
  std::vector<double> errs;
  Rk4<Vec1> rk4;
  for (int n = 10; n <= 160; n *= 2) {
    const double h = t_end / n;
    const auto r = rk4.integrate(forcedDecay, 0.0, Vec1{x0}, t_end, h);
    EXPECT_EQ(r.steps_accepted, n);
    EXPECT_EQ(r.rhs_evaluations, 4 * n);
    EXPECT_EQ(r.t, t_end);
    hs.push_back(h);
    errs.push_back(std::abs(r.x[0] - forcedDecayExact(x0, t_end)));
  }
  const double slope = logLogSlope(hs, errs);
  RecordProperty("rk4_slope", formatNumber(slope, 3));
  EXPECT_NEAR(slope, 4.0, 0.3);
  EXPECT_LT(errs.back(), 1e-8);
}

TEST(Dopri5, FixedStepFifthOrderSolutionConvergesAtFifthOrder) {
  // The propagated solution of DOPRI5 is the 5th-order one (local extrapolation).
  const double t_end = 10.0;
  std::vector<double> hs;
  std::vector<double> errs;
  Dopri5<Vec2> dopri;
  for (int n = 40; n <= 640; n *= 2) {
    const double h = t_end / n;
    const auto r = dopri.integrateFixed(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, t_end, h);
    EXPECT_EQ(r.steps_accepted, n);
    EXPECT_EQ(r.rhs_evaluations, 6 * n);
    hs.push_back(h);
    errs.push_back((r.x - oscillatorExact(t_end)).norm());
  }
  const double slope = logLogSlope(hs, errs);
  RecordProperty("dopri5_fixed_slope", formatNumber(slope, 3));
  EXPECT_NEAR(slope, 5.0, 0.3);
}

TEST(Dopri5, FixedStepConvergesAtFifthOrderOnForcedDecay) {
  // A non-autonomous problem checks the stage times c_i.
  const double x0 = 2.0;
  const double t_end = 5.0;
  std::vector<double> hs;
  std::vector<double> errs;
  Dopri5<Vec1> dopri;
  for (int n = 20; n <= 320; n *= 2) {  // below 20 steps the error is not yet asymptotic
    const double h = t_end / n;
    const auto r = dopri.integrateFixed(forcedDecay, 0.0, Vec1{x0}, t_end, h);
    hs.push_back(h);
    errs.push_back(std::abs(r.x[0] - forcedDecayExact(x0, t_end)));
  }
  EXPECT_NEAR(logLogSlope(hs, errs), 5.0, 0.3);
}

TEST(Dopri5, DenseOutputLocalErrorIsOfFourthOrderInterpolant) {
  // One step of size h from the exact state: the continuous extension has order 4, so its
  // error mid-step is O(h^5), while the step's own 5th-order end point is O(h^6).
  std::vector<double> hs;
  std::vector<double> mid_errs;
  std::vector<double> end_errs;
  for (double h = 0.4; h > 0.02; h /= 2.0) {
    std::vector<DopriDenseOutput<Vec2>> steps;
    const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, h, constantStep(h), {},
                                   [&](const DopriDenseOutput<Vec2>& d) { steps.push_back(d); });
    ASSERT_EQ(r.steps_accepted, 1);
    ASSERT_EQ(steps.size(), 1u);
    const DopriDenseOutput<Vec2>& d = steps.front();
    EXPECT_EQ(d.tStart(), 0.0);
    EXPECT_EQ(d.tEnd(), h);
    // The extension interpolates the step's end points.
    EXPECT_EQ(d(0.0), Vec2(1.0, 0.0));
    EXPECT_LT((d(h) - r.x).norm(), 1e-15);
    hs.push_back(h);
    mid_errs.push_back((d(0.5 * h) - oscillatorExact(0.5 * h)).norm());
    end_errs.push_back((r.x - oscillatorExact(h)).norm());
  }
  const double dense_slope = logLogSlope(hs, mid_errs);
  const double step_slope = logLogSlope(hs, end_errs);
  RecordProperty("dense_local_slope", formatNumber(dense_slope, 3));
  RecordProperty("step_local_slope", formatNumber(step_slope, 3));
  EXPECT_NEAR(dense_slope, 5.0, 0.3);
  EXPECT_NEAR(step_slope, 6.0, 0.3);
}

TEST(Dopri5, DenseOutputIsAsAccurateAsTheStepsAtTightTolerance) {
  // Sampled between the steps of an adaptive run, the dense output must not be much worse
  // than the solution at the step ends (both are set by the tolerance).
  DopriOptions o;
  o.rel_tol = 1e-10;
  o.abs_tol = 1e-12;
  double node_err = 0.0;
  double dense_err = 0.0;
  int samples = 0;
  const auto r = integrateDopri5(
      oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0, o, {}, [&](const DopriDenseOutput<Vec2>& d) {
        node_err = std::max(node_err, (d(d.tEnd()) - oscillatorExact(d.tEnd())).norm());
        for (int k = 1; k < 8; ++k) {
          const double t = d.tStart() + (d.tEnd() - d.tStart()) * k / 8;
          dense_err = std::max(dense_err, (d(t) - oscillatorExact(t)).norm());
          ++samples;
        }
      });
  EXPECT_EQ(r.status, IntegrationStatus::kReachedEnd);
  EXPECT_EQ(samples, 7 * r.steps_accepted);
  RecordProperty("dense_err", formatNumber(dense_err, 3));
  RecordProperty("node_err", formatNumber(node_err, 3));
  EXPECT_LT(node_err, 1e-8);
  EXPECT_LT(dense_err, 3.0 * node_err + 1e-12);
}

// --- Conservation on coast arcs ----------------------------------------------------------

TEST(Dopri5, KeplerOrbitAroundPhobosConservesEnergyAndAngularMomentum) {
  // An inclined ellipse (a = 15 km, e = 0.4) started at periapsis, one full period.
  const double a = 15e3;
  const double e = 0.4;
  const double rp = a * (1.0 - e);
  const double vp = std::sqrt(kGmPhobos * (1.0 + e) / rp);  // vis-viva at periapsis
  const double inc = 0.3;                                   // [rad]
  Vec6 s0;
  s0 << rp, 0.0, 0.0, 0.0, vp * std::cos(inc), vp * std::sin(inc);
  const double period = 2.0 * kPi * std::sqrt(a * a * a / kGmPhobos);
  DopriOptions o;
  o.rel_tol = 1e-12;
  o.abs_tol = 1e-12;
  const auto r = integrateDopri5(kepler, 0.0, s0, period, o);
  ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
  const double e0 = keplerEnergy(s0);
  const double energy_drift = std::abs((keplerEnergy(r.x) - e0) / e0);
  const double h0 = keplerAngularMomentum(s0).norm();
  const double h_drift = (keplerAngularMomentum(r.x) - keplerAngularMomentum(s0)).norm() / h0;
  const double return_err = (r.x.head<3>() - s0.head<3>()).norm() / a;
  RecordProperty("energy_drift", formatNumber(energy_drift, 3));
  RecordProperty("angular_momentum_drift", formatNumber(h_drift, 3));
  RecordProperty("return_error", formatNumber(return_err, 3));
  RecordProperty("steps", std::to_string(r.steps_accepted));
  EXPECT_LT(energy_drift, 1e-9);
  EXPECT_LT(h_drift, 1e-9);
  // After one period the orbit closes: the state error is the global error of the run.
  EXPECT_LT(return_err, 1e-8);
}

TEST(Dopri5, BallisticHopOnPhobosConservesEnergyUntilTouchdown) {
  // A hop from the surface (r = R) in inverse-square gravity, stopped by a terminal event at
  // touchdown r = R: energy is conserved along the arc and the touchdown radius is R.
  const double radius = 11.08e3;  // Phobos mean radius [m]
  Vec6 s0;
  s0 << radius, 0.0, 0.0, 3.0, 2.0, 0.5;  // radial 3 m/s, tangential 2.06 m/s
  std::vector<Event<Vec6>> events{
      {.g = [radius](double, const Vec6& s) { return s.head<3>().norm() - radius; },
       .direction = EventDirection::kFalling,
       .terminal = true,
       .name = "touchdown"}};
  DopriOptions o;
  o.rel_tol = 1e-12;
  o.abs_tol = 1e-12;
  const auto r = integrateDopri5(kepler, 0.0, s0, 1e5, o, events);
  ASSERT_EQ(r.status, IntegrationStatus::kEvent);
  ASSERT_EQ(r.events.size(), 1u);  // the launch from r = R is not an event
  EXPECT_GT(r.t, 100.0);           // a hop of minutes on Phobos
  EXPECT_NEAR(r.x.head<3>().norm(), radius, 1e-6);
  EXPECT_LT(std::abs((keplerEnergy(r.x) - keplerEnergy(s0)) / keplerEnergy(s0)), 1e-10);
  // Angular momentum is conserved too, and the motion stays in its initial plane.
  EXPECT_LT((keplerAngularMomentum(r.x) - keplerAngularMomentum(s0)).norm() /
                keplerAngularMomentum(s0).norm(),
            1e-10);
}

// --- Error control -------------------------------------------------------------------------

TEST(Dopri5, GlobalErrorScalesWithTolerance) {
  // With per-step error control the global error is proportional to the tolerance: the
  // log-log slope of error against tolerance is 1, and the error stays within a modest
  // multiple of it.
  std::vector<double> tols;
  std::vector<double> errs;
  for (double tol = 1e-5; tol >= 0.99e-11; tol /= 10.0) {
    DopriOptions o;
    o.rel_tol = tol;
    o.abs_tol = tol;
    const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0, o);
    ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
    const double err = (r.x - oscillatorExact(10.0)).norm();
    tols.push_back(tol);
    errs.push_back(err);
    EXPECT_LT(err, 100.0 * tol) << "tol " << tol;
  }
  const double slope = logLogSlope(tols, errs);
  RecordProperty("error_vs_tol_slope", formatNumber(slope, 3));
  EXPECT_NEAR(slope, 1.0, 0.3);
}

TEST(Dopri5, CountsRightHandSideCallsAndSteps) {
  // 1 call at t0, 1 for the initial step estimate, then 6 per attempted step (FSAL).
  DopriOptions o;
  o.rel_tol = 1e-8;
  const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0, o);
  EXPECT_GT(r.steps_accepted, 10);
  EXPECT_EQ(r.rhs_evaluations, 2 + 6 * (r.steps_accepted + r.steps_rejected));
  EXPECT_EQ(r.t, 10.0);
  EXPECT_GT(r.h_next, 0.0);
}

TEST(Dopri5, StepRatioBoundsAreExact) {
  // fac_max = 1: the controller may never grow the step, not even by the 1e-7 of its
  // approximate factor (which would compound over the steps). Steps as t_new - t, to the
  // rounding of t.
  std::vector<double> steps;
  DopriOptions o{.rel_tol = 1e-6, .abs_tol = 1e-9};
  o.h_init = 0.01;
  o.fac_max = 1.0;
  const auto r = integrateDopri5(
      oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0, o, {},
      [&](const DopriDenseOutput<Vec2>& d) { steps.push_back(d.tEnd() - d.tStart()); });
  ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
  ASSERT_GT(steps.size(), 100u);
  for (std::size_t i = 0; i + 1 < steps.size(); ++i) {  // the last one may stretch by 1%
    EXPECT_LE(steps[i], 0.01 * (1.0 + 1e-12)) << i;
    if (i > 0) {
      EXPECT_LE(steps[i], steps[i - 1] * (1.0 + 1e-12)) << i;
    }
  }
  EXPECT_EQ(r.steps_rejected, 0);  // 0.01 s is well within the tolerance
}

TEST(Dopri5, FastTransientIsRejectedThenRecovered) {
  // x' = -50 (x - cos t): a fast transient, then a slow solution. From a far too big h_init
  // the controller must reject and cut the step during the transient, then still meet the
  // tolerance.
  const double lambda = 50.0;
  const auto rhs = [lambda](double t, const Vec1& x, Vec1& dxdt) {
    dxdt[0] = -lambda * (x[0] - std::cos(t));
  };
  // x = A cos t + B sin t + C e^{-lambda t}, A = l^2/(1+l^2), B = l/(1+l^2), C = x0 - A.
  const double a = lambda * lambda / (1.0 + lambda * lambda);
  const double b = lambda / (1.0 + lambda * lambda);
  const double x0 = 0.0;
  const auto exact = [&](double t) {
    return a * std::cos(t) + b * std::sin(t) + (x0 - a) * std::exp(-lambda * t);
  };
  DopriOptions o;
  o.rel_tol = 1e-9;
  o.abs_tol = 1e-12;
  o.h_init = 1.0;
  const auto r = integrateDopri5(rhs, 0.0, Vec1{x0}, 3.0, o);
  ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
  EXPECT_GT(r.steps_rejected, 0);
  EXPECT_NEAR(r.x[0], exact(3.0), 1e-7);
}

TEST(Dopri5, IntegratesBackwardsInTime) {
  const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, -5.0,
                                 DopriOptions{.rel_tol = 1e-11, .abs_tol = 1e-13});
  ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
  EXPECT_EQ(r.t, -5.0);
  EXPECT_LT(r.h_next, 0.0);
  EXPECT_LT((r.x - oscillatorExact(-5.0)).norm(), 1e-9);
}

TEST(Dopri5, DynamicSizeStateMatchesFixedSize) {
  const auto fixed = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0);
  const Eigen::VectorXd x0 = Eigen::Vector2d{1.0, 0.0};
  const auto dynamic = integrateDopri5(oscillator<Eigen::VectorXd>, 0.0, x0, 10.0);
  ASSERT_EQ(dynamic.x.size(), 2);
  EXPECT_EQ(dynamic.steps_accepted, fixed.steps_accepted);
  EXPECT_EQ(dynamic.steps_rejected, fixed.steps_rejected);
  EXPECT_LT((dynamic.x - fixed.x).norm(), 1e-13);
  // Rk4 with a dynamic state too.
  const auto rk = integrateRk4(oscillator<Eigen::VectorXd>, 0.0, x0, 1.0, 1e-3);
  EXPECT_LT((rk.x - oscillatorExact(1.0)).norm(), 1e-11);
}

TEST(Dopri5, ZeroLengthIntervalReturnsTheInitialState) {
  int calls = 0;
  const auto r = integrateDopri5(
      [&](double t, const Vec2& x, Vec2& dxdt) {
        ++calls;
        oscillator(t, x, dxdt);
      },
      1.0, Vec2{0.5, 0.25}, 1.0);
  EXPECT_EQ(r.status, IntegrationStatus::kReachedEnd);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_EQ(r.x, Vec2(0.5, 0.25));
  EXPECT_EQ(calls, 0);
}

TEST(Dopri5, ReportsMaxSteps) {
  DopriOptions o;
  o.max_steps = 5;
  const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 100.0, o);
  EXPECT_EQ(r.status, IntegrationStatus::kMaxSteps);
  EXPECT_EQ(r.steps_accepted + r.steps_rejected, 5);
  EXPECT_GT(r.t, 0.0);
  EXPECT_LT(r.t, 100.0);
  // The state returned is the solution at the time reached.
  EXPECT_LT((r.x - oscillatorExact(r.t)).norm(), 1e-7);
}

TEST(Dopri5, ReportsStepSizeUnderflowAtAFiniteTimeBlowUp) {
  // x' = x^2, x(0) = 1: x = 1 / (1 - t) blows up at t = 1.
  const auto r = integrateDopri5([](double, const Vec1& x, Vec1& dxdt) { dxdt[0] = x[0] * x[0]; },
                                 0.0, Vec1{1.0}, 2.0);
  EXPECT_EQ(r.status, IntegrationStatus::kStepSizeUnderflow);
  EXPECT_LT(r.t, 1.0);
  EXPECT_GT(r.x[0], 1e9);
  // Locally x = 1 / (t_s - t): the numerical blow-up time t + 1/x is the exact one to within
  // the global error of the run.
  EXPECT_NEAR(r.t + 1.0 / r.x[0], 1.0, 1e-8);
}

TEST(Dopri5, NonFiniteRightHandSideIsRejectedNotPropagated) {
  // f is NaN for x > 1.5 (outside the true solution x = e^t on [0, 0.4]): a large first step
  // that overshoots must be rejected and the result stay exact.
  const auto rhs = [](double, const Vec1& x, Vec1& dxdt) {
    dxdt[0] = x[0] > 1.5 ? std::nan("") : x[0];
  };
  DopriOptions o;
  o.h_init = 5.0;
  const auto r = integrateDopri5(rhs, 0.0, Vec1{1.0}, 0.4, o);
  ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
  EXPECT_GT(r.steps_rejected, 0);
  EXPECT_NEAR(r.x[0], std::exp(0.4), 1e-8);
}

// --- Observers ----------------------------------------------------------------------------

TEST(Dopri5, RecorderSeesEveryAcceptedStep) {
  TrajectoryRecorder<Vec2> rec;
  DopriOptions o;
  o.rel_tol = 1e-10;
  const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 6.0, o, {}, rec);
  ASSERT_EQ(rec.t.size(), static_cast<std::size_t>(r.steps_accepted + 1));
  ASSERT_EQ(rec.x.size(), rec.t.size());
  EXPECT_EQ(rec.t.front(), 0.0);
  EXPECT_EQ(rec.t.back(), 6.0);
  EXPECT_EQ(rec.x.back(), r.x);
  for (std::size_t i = 0; i < rec.t.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(rec.t[i], rec.t[i - 1]);
    }
    EXPECT_LT((rec.x[i] - oscillatorExact(rec.t[i])).norm(), 1e-8) << "t = " << rec.t[i];
  }
}

TEST(Rk4, RecorderSeesEquallySpacedSteps) {
  TrajectoryRecorder<Vec2> rec;
  // h = 0.3 does not divide 1: it is shrunk to 1/4.
  const auto r = integrateRk4(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 1.0, 0.3, rec);
  EXPECT_EQ(r.steps_accepted, 4);
  ASSERT_EQ(rec.t.size(), 5u);
  for (std::size_t i = 0; i < rec.t.size(); ++i) {
    EXPECT_DOUBLE_EQ(rec.t[i], 0.25 * static_cast<double>(i));
  }
  EXPECT_EQ(rec.t.back(), 1.0);
}

// --- Events -------------------------------------------------------------------------------

TEST(Dopri5, LocatesProjectileTouchdownOnMars) {
  // From (0, 2 m) at (1.5, 3) m/s: z = z0 + vz t - g t^2 / 2 = 0 at
  // t = (vz + sqrt(vz^2 + 2 g z0)) / g.
  const double z0 = 2.0;
  const double vx = 1.5;
  const double vz = 3.0;
  const double t_exact = (vz + std::sqrt(vz * vz + 2.0 * kG * z0)) / kG;
  std::vector<Event<Vec4>> events{{.g = [](double, const Vec4& s) { return s[1]; },
                                   .direction = EventDirection::kFalling,
                                   .terminal = true,
                                   .name = "touchdown"}};
  TrajectoryRecorder<Vec4> rec;
  const auto r =
      integrateDopri5(ballistic, 0.0, Vec4{0.0, z0, vx, vz}, 100.0, DopriOptions{}, events, rec);
  ASSERT_EQ(r.status, IntegrationStatus::kEvent);
  ASSERT_EQ(r.events.size(), 1u);
  const EventHit<Vec4>& hit = r.events.front();
  EXPECT_EQ(hit.index, 0u);
  EXPECT_FALSE(hit.rising);
  EXPECT_TRUE(hit.terminal);
  EXPECT_NEAR(hit.t, t_exact, 1e-9);
  EXPECT_EQ(r.t, hit.t);
  EXPECT_EQ(r.x, hit.x);
  const Vec4 exact{vx * t_exact, 0.0, vx, vz - kG * t_exact};
  EXPECT_LT((r.x - exact).norm(), 1e-9);
  // The observer's last point is the touchdown, and it never saw the ground passed.
  EXPECT_EQ(rec.t.back(), r.t);
  for (double t : rec.t) EXPECT_LE(t, r.t);
  RecordProperty("touchdown_time_error", formatNumber(std::abs(hit.t - t_exact), 3));
}

TEST(Dopri5, LaunchFromTheGroundIsNotATouchdown) {
  // A hop starting at z = 0 (g = 0 at t0) lands once, at t = 2 vz / g.
  const double vz = 2.5;
  std::vector<Event<Vec4>> events{{.g = [](double, const Vec4& s) { return s[1]; },
                                   .direction = EventDirection::kBoth,
                                   .terminal = true}};
  const auto r = integrateDopri5(ballistic, 0.0, Vec4{0.0, 0.0, 1.0, vz}, 10.0, {}, events);
  ASSERT_EQ(r.status, IntegrationStatus::kEvent);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.t, 2.0 * vz / kG, 1e-9);
  EXPECT_FALSE(r.events.front().rising);
  // Restarting from the touchdown state does not fire the same crossing again.
  const auto again = integrateDopri5(ballistic, r.t, r.x, r.t + 1.0, {}, events);
  EXPECT_EQ(again.status, IntegrationStatus::kReachedEnd);
  EXPECT_TRUE(again.events.empty());
}

TEST(Dopri5, LocatesEveryZeroCrossingOfAnOscillator) {
  // x = cos 2t crosses zero at t_k = (k + 1/2) pi / 2, falling first then alternating.
  std::vector<Event<Vec2>> events{{.g = [](double, const Vec2& x) { return x[0]; }}};
  const double t_end = 20.0;
  const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, t_end,
                                 DopriOptions{.rel_tol = 1e-10, .abs_tol = 1e-12}, events);
  ASSERT_EQ(r.status, IntegrationStatus::kReachedEnd);
  const auto expected = static_cast<std::size_t>(std::floor(t_end * kOmega / kPi - 0.5)) + 1;
  ASSERT_EQ(r.events.size(), expected);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    const EventHit<Vec2>& hit = r.events[k];
    const double t_k = (static_cast<double>(k) + 0.5) * kPi / kOmega;
    worst = std::max(worst, std::abs(hit.t - t_k));
    EXPECT_NEAR(hit.t, t_k, 1e-9) << k;
    EXPECT_EQ(hit.rising, k % 2 == 1) << k;
    EXPECT_FALSE(hit.terminal);
    EXPECT_LT((hit.x - oscillatorExact(hit.t)).norm(), 1e-8) << k;
  }
  RecordProperty("oscillator_crossing_worst_error", formatNumber(worst, 3));
}

TEST(Dopri5, DirectionFilterKeepsOnlyFallingCrossings) {
  std::vector<Event<Vec2>> events{
      {.g = [](double, const Vec2& x) { return x[0]; }, .direction = EventDirection::kFalling}};
  const auto r = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 20.0,
                                 DopriOptions{.rel_tol = 1e-10, .abs_tol = 1e-12}, events);
  ASSERT_EQ(r.events.size(), 7u);  // t = pi/4 + k pi < 20
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    EXPECT_NEAR(r.events[k].t, kPi / 4.0 + static_cast<double>(k) * kPi, 1e-9) << k;
    EXPECT_FALSE(r.events[k].rising);
  }
  std::vector<Event<Vec2>> rising{
      {.g = [](double, const Vec2& x) { return x[0]; }, .direction = EventDirection::kRising}};
  const auto rr = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 20.0,
                                  DopriOptions{.rel_tol = 1e-10, .abs_tol = 1e-12}, rising);
  ASSERT_EQ(rr.events.size(), 6u);  // t = 3 pi/4 + k pi < 20
  EXPECT_NEAR(rr.events.front().t, 0.75 * kPi, 1e-9);
  EXPECT_TRUE(rr.events.front().rising);
}

TEST(Dopri5, TerminalEventStopsAtTheExactState) {
  // x = cos 2t first falls through 0.3 at t* = acos(0.3) / 2; a non-terminal event at 0.8
  // fires before it and one at -0.5 would fire after it, but integration stops at t*.
  const auto level = [](double c) { return [c](double, const Vec2& x) { return x[0] - c; }; };
  std::vector<Event<Vec2>> events{
      {.g = level(-0.5), .name = "after"},
      {.g = level(0.3), .direction = EventDirection::kFalling, .terminal = true, .name = "stop"},
      {.g = level(0.8), .name = "before"}};
  int calls_after_stop = 0;
  double t_stop = 0.0;
  const auto r = integrateDopri5(
      [&](double t, const Vec2& x, Vec2& dxdt) {
        if (t_stop > 0.0 && t > t_stop + 1.0) ++calls_after_stop;
        oscillator(t, x, dxdt);
      },
      0.0, Vec2{1.0, 0.0}, 10.0, DopriOptions{.rel_tol = 1e-10, .abs_tol = 1e-12}, events);
  const double t_exact = std::acos(0.3) / kOmega;
  ASSERT_EQ(r.status, IntegrationStatus::kEvent);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].index, 2u);
  EXPECT_NEAR(r.events[0].t, std::acos(0.8) / kOmega, 1e-9);
  EXPECT_EQ(r.events[1].index, 1u);
  EXPECT_TRUE(r.events[1].terminal);
  EXPECT_NEAR(r.t, t_exact, 1e-9);
  EXPECT_LT((r.x - oscillatorExact(t_exact)).norm(), 1e-9);
  EXPECT_NEAR(r.x[0], 0.3, 1e-9);
  EXPECT_EQ(calls_after_stop, 0);
  RecordProperty("terminal_time_error", formatNumber(std::abs(r.t - t_exact), 3));
  RecordProperty("terminal_state_error", formatNumber((r.x - oscillatorExact(t_exact)).norm(), 3));
}

TEST(Dopri5, DenseEventStateIsCloseToRefinedOne) {
  // Without refinement the event state comes from the 4th-order dense output: still at the
  // tolerance's accuracy, and no extra right-hand side calls.
  std::vector<Event<Vec2>> events{{.g = [](double, const Vec2& x) { return x[0] - 0.3; },
                                   .direction = EventDirection::kFalling,
                                   .terminal = true}};
  DopriOptions o{.rel_tol = 1e-10, .abs_tol = 1e-12};
  o.refine_event_state = false;
  const auto dense = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0, o, events);
  o.refine_event_state = true;
  const auto refined = integrateDopri5(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 10.0, o, events);
  const double t_exact = std::acos(0.3) / kOmega;
  EXPECT_NEAR(dense.t, t_exact, 1e-9);
  EXPECT_LT((dense.x - oscillatorExact(t_exact)).norm(), 1e-8);
  EXPECT_EQ(refined.rhs_evaluations, dense.rhs_evaluations + 5);
  EXPECT_EQ(dense.t, refined.t);
}

TEST(Dopri5, LocatesEventsWhenIntegratingBackwards) {
  // Backwards from touchdown to the launch point z = 0 of a hop: t = 0 from t = 2 vz / g.
  const double vz = 2.0;
  const double t_land = 2.0 * vz / kG;
  const Vec4 landing{1.0 * t_land, 0.0, 1.0, -vz};
  std::vector<Event<Vec4>> events{{.g = [](double, const Vec4& s) { return s[1]; },
                                   .direction = EventDirection::kFalling,
                                   .terminal = true}};
  // Going backwards from the landing, z first rises then falls to 0 at launch.
  const auto r = integrateDopri5(ballistic, t_land, landing, -10.0, {}, events);
  ASSERT_EQ(r.status, IntegrationStatus::kEvent);
  EXPECT_NEAR(r.t, 0.0, 1e-9);
  EXPECT_LT((r.x - Vec4(0.0, 0.0, 1.0, vz)).norm(), 1e-9);
}

TEST(RootFinding, BrentFindsTheFixedPointOfCosine) {
  int calls = 0;
  const auto f = [&](double x) {
    ++calls;
    return std::cos(x) - x;
  };
  const RootResult r = brentRoot(f, 0.0, 1.0, f(0.0), f(1.0), 1e-14);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 0.7390851332151607, 1e-14);
  EXPECT_LT(r.evaluations, 12);  // superlinear: bisection would need ~47
}

TEST(RootFinding, BrentBisectsADiscontinuity) {
  // No root, but a sign change at 0.3: the bracket still shrinks onto it.
  const auto f = [](double x) { return x < 0.3 ? -1.0 : 1.0; };
  const RootResult r = brentRoot(f, 1.0, 0.0, 1.0, -1.0, 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 0.3, 1e-12);
  const RootResult capped = brentRoot(f, 0.0, 1.0, -1.0, 1.0, 1e-12, 5);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.evaluations, 5);
}

// --- Bad arguments ------------------------------------------------------------------------

template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(Dopri5, BadOptionsThrowInputErrorNamingTheValue) {
  const auto with = [](auto set) {
    DopriOptions o;
    set(o);
    return inputErrorOf([&] { Dopri5<Vec2>{o}; });
  };
  EXPECT_EQ(with([](DopriOptions& o) { o.rel_tol = -1e-6; }), "'rel_tol' must be >= 0, got -1e-06");
  EXPECT_EQ(with([](DopriOptions& o) { o.abs_tol = -1.0; }), "'abs_tol' must be >= 0, got -1");
  EXPECT_EQ(with([](DopriOptions& o) {
              o.rel_tol = 0.0;
              o.abs_tol = 0.0;
            }),
            "'abs_tol' must be > 0 when rel_tol is 0, got 0");
  EXPECT_EQ(with([](DopriOptions& o) { o.h_init = -0.1; }), "'h_init' must be >= 0 s, got -0.1");
  EXPECT_EQ(with([](DopriOptions& o) { o.h_max = 0.0; }), "'h_max' must be > 0 s, got 0");
  EXPECT_EQ(with([](DopriOptions& o) { o.max_steps = 0; }), "'max_steps' must be > 0, got 0");
  EXPECT_EQ(with([](DopriOptions& o) { o.safety = 1.5; }), "'safety' must be in (0, 1], got 1.5");
  EXPECT_EQ(with([](DopriOptions& o) { o.fac_max = 0.5; }), "'fac_max' must be >= 1, got 0.5");
  EXPECT_EQ(with([](DopriOptions& o) { o.event_time_tol = 0.0; }),
            "'event_time_tol' must be > 0 s, got 0");
  EXPECT_EQ(with([](DopriOptions& o) { o.rel_tol = std::nan(""); }),
            "'rel_tol' must be >= 0, got nan");
}

TEST(Dopri5, BadProblemThrowsInputError) {
  Dopri5<Vec2> dopri;
  EXPECT_EQ(inputErrorOf([&] {
              (void)dopri.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, std::nan(""));
            }),
            "'t_end' must be finite, got nan");
  EXPECT_EQ(inputErrorOf([&] {
              (void)dopri.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, std::nan("")}, 1.0);
            }),
            "'x0' component 1 must be finite, got nan");
  Dopri5<Eigen::VectorXd> dyn;
  EXPECT_EQ(inputErrorOf([&] {
              (void)dyn.integrate(oscillator<Eigen::VectorXd>, 0.0, Eigen::VectorXd{}, 1.0);
            }),
            "'x0' must not be empty");
  std::vector<Event<Vec2>> no_g{{.name = "touchdown"}};
  EXPECT_EQ(inputErrorOf([&] {
              (void)dopri.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 1.0, no_g);
            }),
            "'events' event 0 ('touchdown') has no function g");
  EXPECT_EQ(inputErrorOf([&] {
              (void)dopri.integrateFixed(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 1.0, -0.1);
            }),
            "'h' must have the sign of t_end - t0 = 1 s, got -0.1");
}

TEST(Rk4, BadStepThrowsInputError) {
  Rk4<Vec2> rk4;
  EXPECT_EQ(inputErrorOf([&] {
              (void)rk4.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, -1.0, 0.1);
            }),
            "'h' must have the sign of t_end - t0 = -1 s, got 0.1");
  EXPECT_EQ(inputErrorOf([&] {
              (void)rk4.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 1.0, 0.0);
            }),
            "'h' must be finite and non-zero [s], got 0");
  EXPECT_EQ(inputErrorOf([&] {
              (void)rk4.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, 1.0, 1e-300);
            }),
            "'h' gives more than 1e12 steps over 1 s, got 1e-300");
  // Backwards with a negative step is fine.
  const auto r = rk4.integrate(oscillator<Vec2>, 0.0, Vec2{1.0, 0.0}, -1.0, -1e-3);
  EXPECT_LT((r.x - oscillatorExact(-1.0)).norm(), 1e-11);
}

}  // namespace
}  // namespace cliffhop::dynamics
