#pragma once
/// \file integrator.hpp
/// The inline ODE integrators of cliffhop: fixed-step classic Runge–Kutta 4 (Rk4) and the
/// adaptive Dormand–Prince 5(4) pair (Dopri5) with dense output and event location, as in
/// Hairer, Nørsett & Wanner, "Solving Ordinary Differential Equations I" (2nd ed.), II.4–II.6
/// and their code DOPRI5. Their options are in integrator_options.hpp (for the structs that
/// hold them without integrating), the step-size controller's power in controller_power.hpp.
///
/// States are Eigen column vectors of doubles (see ode_state.hpp); with a fixed size
/// `Eigen::Matrix<double, N, 1>` no step allocates. A right-hand side is any callable
/// `void(double t, const State& x, State& dxdt)`. Times are in seconds throughout cliffhop,
/// but nothing here depends on the unit: the tolerances are in the units of the state.
///
/// \code
///   using State = Eigen::Matrix<double, 6, 1>;
///   Dopri5<State> dopri({.rel_tol = 1e-10, .abs_tol = 1e-12});
///   std::vector<Event<State>> events{{.g = [](double, const State& x) { return x[2]; },
///                                     .direction = EventDirection::kFalling,
///                                     .terminal = true, .name = "touchdown"}};
///   auto r = dopri.integrate(rhs, 0.0, x0, 10.0, events);
///   if (r.status == IntegrationStatus::kEvent) { /* r.t, r.x: touchdown */ }
/// \endcode

#include <algorithm>
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/dynamics/controller_power.hpp"
#include "cliffhop/dynamics/dense_output.hpp"
#include "cliffhop/dynamics/dopri5_tableau.hpp"
#include "cliffhop/dynamics/event.hpp"
#include "cliffhop/dynamics/integrator_options.hpp"
#include "cliffhop/dynamics/ode_state.hpp"
#include "cliffhop/dynamics/root_finding.hpp"

namespace cliffhop::dynamics {

/// Why an integration stopped.
enum class IntegrationStatus {
  kReachedEnd,         ///< reached t_end
  kEvent,              ///< a terminal event fired (the last entry of IntegrationResult::events)
  kStepSizeUnderflow,  ///< the step size needed fell below the resolution of t
  kMaxSteps,           ///< DopriOptions::max_steps steps were attempted
};

/// Lower-case name of \p s ("reached_end", "event", ...), for messages and reports.
[[nodiscard]] constexpr const char* toString(IntegrationStatus s) noexcept {
  switch (s) {
    case IntegrationStatus::kReachedEnd:
      return "reached_end";
    case IntegrationStatus::kEvent:
      return "event";
    case IntegrationStatus::kStepSizeUnderflow:
      return "step_size_underflow";
    case IntegrationStatus::kMaxSteps:
      return "max_steps";
  }
  return "?";
}

/// Outcome of an integration.
template <OdeState State>
struct IntegrationResult {
  IntegrationStatus status{IntegrationStatus::kReachedEnd};  ///< why it stopped
  double t{0.0};                    ///< time reached [s]: t_end, an event time, or where it gave up
  State x;                          ///< state at t
  std::int64_t steps_accepted{0};   ///< accepted steps
  std::int64_t steps_rejected{0};   ///< rejected step attempts (adaptive only)
  std::int64_t rhs_evaluations{0};  ///< calls of the right-hand side
  double h_next{0.0};  ///< signed step the controller proposes to continue with [s] (adaptive)
  std::vector<EventHit<State>> events;  ///< events that fired, in time order
};

/// The observer to pass for none.
struct NoObserver {};

/// Called as `obs(t, x)` at the initial point, at the end of every accepted step and at the
/// time a terminal event stopped the integration.
template <class O, class State>
concept PointObserver = std::invocable<O&, double, const State&>;

/// Called as `obs(step)` once per accepted step with its dense output, valid over
/// [step.tStart(), step.tEnd()] (cut at the event time when a terminal event stops it):
/// sample the trajectory at any times from it. Adaptive integrator only.
template <class O, class State>
concept StepObserver = std::invocable < O&,
        const DopriDenseOutput<State>
& > ;

/// A point observer that records every (t, x) it is given.
template <OdeState State>
struct TrajectoryRecorder {
  std::vector<double> t;  ///< times [s]
  std::vector<State> x;   ///< states at those times
  void operator()(double time, const State& state) {
    t.push_back(time);
    x.push_back(state);
  }
};

namespace detail {

template <class O>
inline constexpr bool kNoObserver = std::is_same_v<std::remove_cvref_t<O>, NoObserver>;

/// Throws InputError unless t0, t_end and x0 are finite and x0 is not empty.
template <OdeState State>
void checkProblem(double t0, const State& x0, double t_end) {
  if (!std::isfinite(t0)) throw InputError("must be finite, got " + formatNumber(t0), "t0");
  if (!std::isfinite(t_end)) {
    throw InputError("must be finite, got " + formatNumber(t_end), "t_end");
  }
  if (x0.size() == 0) throw InputError("must not be empty", "x0");
  for (Eigen::Index i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) {
      throw InputError(
          "component " + std::to_string(i) + " must be finite, got " + formatNumber(x0[i]), "x0");
    }
  }
}

/// Number of fixed steps of about \p h from \p t0 to \p t_end: ceil((t_end - t0) / h), the step
/// being shrunk to fit. Throws InputError if h is zero, not finite, or points away from t_end.
inline std::int64_t fixedStepCount(double t0, double t_end, double h) {
  if (!std::isfinite(h) || h == 0.0) {
    throw InputError("must be finite and non-zero [s], got " + formatNumber(h), "h");
  }
  const double span = t_end - t0;
  if (span == 0.0) return 0;
  if ((span > 0.0) != (h > 0.0)) {
    throw InputError(
        "must have the sign of t_end - t0 = " + formatNumber(span) + " s, got " + formatNumber(h),
        "h");
  }
  const double n = std::max(1.0, std::ceil(span / h * (1.0 - 1e-12)));
  if (!(n <= 1e12)) {
    throw InputError(
        "gives more than 1e12 steps over " + formatNumber(span) + " s, got " + formatNumber(h),
        "h");
  }
  return static_cast<std::int64_t>(n);
}

/// The number of components of \p x, a constant for fixed-size states.
template <OdeState State>
[[nodiscard]] constexpr Eigen::Index stateSize(const State& x) noexcept {
  if constexpr (State::SizeAtCompileTime != Eigen::Dynamic) {
    return State::SizeAtCompileTime;
  } else {
    return x.size();
  }
}

/// out = x + sum_j c_j k_j (the terms added in order), component by component. Plain loops
/// over the coefficients rather than Eigen expressions: an expression is a tree of function
/// templates that GCC inlines only while the translation unit's inlining budget lasts
/// (--param inline-unit-growth), and the integrator must not depend on what else is in its
/// user's file (GCC vectorises the loop too). \p out may be one of the inputs only if it is
/// read at the same component it is written.
template <OdeState State, class... Terms>
void combine(State& out, const State& x, const Terms&... terms) {
  const Eigen::Index n = stateSize(x);
  double* o = out.data();
  const double* xp = x.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    double acc = xp[i];
    ((acc += terms.first * terms.second[i]), ...);
    o[i] = acc;
  }
}

/// A term c k of combine().
template <OdeState State>
[[nodiscard]] std::pair<double, const double*> term(double c, const State& k) noexcept {
  return {c, k.data()};
}

}  // namespace detail

/// Classic 4th-order Runge–Kutta with fixed steps. Holds its work vectors, so reuse one
/// instance for many solves of dynamic-size states.
template <OdeState State>
class Rk4 {
 public:
  /// Integrates from (\p t0, \p x0) to \p t_end in ceil((t_end - t0) / h) equal steps (\p h is
  /// shrunk to fit; its sign must be that of t_end - t0). \p observer: NoObserver or a
  /// PointObserver. Throws InputError on bad arguments.
  template <class Rhs, class Observer = NoObserver>
  requires OdeRhs<Rhs, State> IntegrationResult<State> integrate(Rhs&& rhs, double t0,
                                                                 const State& x0, double t_end,
                                                                 double h,
                                                                 Observer&& observer = Observer{}) {
    static_assert(detail::kNoObserver<Observer> || PointObserver<Observer, State>,
                  "the observer must be callable as obs(double t, const State& x)");
    detail::checkProblem(t0, x0, t_end);
    const std::int64_t n = detail::fixedStepCount(t0, t_end, h);
    resize(x0.size());
    IntegrationResult<State> res;
    res.x = x0;
    if constexpr (!detail::kNoObserver<Observer>) observer(t0, std::as_const(res.x));
    const double hs = n > 0 ? (t_end - t0) / static_cast<double>(n) : 0.0;
    double t = t0;
    for (std::int64_t k = 1; k <= n; ++k) {
      const double t_new = k == n ? t_end : t0 + static_cast<double>(k) * hs;
      step(rhs, t, res.x, t_new - t);
      t = t_new;
      if constexpr (!detail::kNoObserver<Observer>) observer(t, std::as_const(res.x));
    }
    res.t = t_end;
    res.steps_accepted = n;
    res.rhs_evaluations = 4 * n;
    return res;
  }

  /// One RK4 step of size \p h (signed) from (\p t, \p x), in place (4 calls of \p rhs).
  template <class Rhs>
  requires OdeRhs<Rhs, State>
  void step(Rhs&& rhs, double t, State& x, double h) {
    resize(x.size());
    const double h2 = 0.5 * h;
    rhs(t, std::as_const(x), k1_);
    xs_.noalias() = x + h2 * k1_;
    rhs(t + h2, std::as_const(xs_), k2_);
    xs_.noalias() = x + h2 * k2_;
    rhs(t + h2, std::as_const(xs_), k3_);
    xs_.noalias() = x + h * k3_;
    rhs(t + h, std::as_const(xs_), k4_);
    x += (h / 6.0) * (k1_ + 2.0 * (k2_ + k3_) + k4_);
  }

 private:
  void resize(Eigen::Index n) {
    k1_.resize(n);
    k2_.resize(n);
    k3_.resize(n);
    k4_.resize(n);
    xs_.resize(n);
  }

  State k1_;
  State k2_;
  State k3_;
  State k4_;
  State xs_;
};

/// Adaptive Dormand–Prince 5(4) with FSAL, Hairer's error norm, PI step-size control, initial
/// step selection, dense output and event location. Integrates forwards or backwards in
/// time. Holds its work vectors (reuse one instance for many solves of dynamic-size states);
/// not thread-safe: use one instance per thread.
///
/// A step costs 6 calls of the right-hand side and about 30 vector multiply-adds; the state
/// and the last stage are handed on to the next step by pointer, not copied.
template <OdeState State>
class Dopri5 {
 public:
  /// Throws InputError if \p options is invalid (see validate()).
  explicit Dopri5(const DopriOptions& options = {}) : options_(options) {
    validate(options_);
    err_power_ = detail::sharedControllerPower(0.5 * (0.2 - 0.75 * options_.beta));
    facold_power_ = detail::sharedControllerPower(-0.5 * options_.beta);
  }

  [[nodiscard]] const DopriOptions& options() const noexcept { return options_; }

  /// Integrates x' = rhs(t, x) from (\p t0, \p x0) to \p t_end (before t0 to go backwards),
  /// stopping early at the first terminal event of \p events. Every accepted step is checked
  /// for crossings of each event (see Event), each located with Brent's method on the dense
  /// output to DopriOptions::event_time_tol. \p observer: NoObserver, a PointObserver or a
  /// StepObserver. Throws InputError on bad arguments; failures of the integration itself are
  /// reported in IntegrationResult::status.
  ///
  /// Never inlined into its caller, nor are initialStep() and locateEvents() (once per
  /// integration, once per step with events) into it: GCC's inliner has budgets per function
  /// and per translation unit (--param large-function-growth, inline-unit-growth), and a whole
  /// integrator inlined into a caller that integrates twice spent them before the right-hand
  /// side's calls in the step loop were reached (4 of its 6 calls a step stayed out of line on
  /// the hop of bench_integrator). Kept apart, the step loop is what the budget is spent on.
  template <class Rhs, class Observer = NoObserver>
  requires OdeRhs<Rhs, State>
  [[gnu::noinline]] IntegrationResult<State> integrate(Rhs&& rhs, double t0, const State& x0,
                                                       double t_end,
                                                       std::span<const Event<State>> events = {},
                                                       Observer&& observer = Observer{}) {
    static_assert(detail::kNoObserver<Observer> || PointObserver<Observer, State> ||
                      StepObserver<Observer, State>,
                  "the observer must be callable as obs(double t, const State& x) or "
                  "obs(const DopriDenseOutput<State>& step)");
    detail::checkProblem(t0, x0, t_end);
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (!events[i].g) {
        throw InputError(
            "event " + std::to_string(i) + " ('" + events[i].name + "') has no function g",
            "events");
      }
    }
    resize(x0.size());
    const DopriOptions& o = options_;
    IntegrationResult<State> res;
    // The state and first stage of the current step, and those of the next one: an accepted
    // step swaps the pointers (FSAL: the last stage of a step is the first of the next). For a
    // fixed-size state they point to locals of this function, as the stages are (kLocalWork).
    State local_x;
    State local_x_new;
    State local_k1;
    State local_k7;
    Stages local_stages;
    State* x = kLocalWork ? &local_x : &xa_;
    State* x_new = kLocalWork ? &local_x_new : &xb_;
    State* k1 = kLocalWork ? &local_k1 : &k1_;
    State* k7 = kLocalWork ? &local_k7 : &k7_;
    Stages& st = kLocalWork ? local_stages : stages_;
    double t = t0;
    *x = x0;
    notifyPoint(observer, t, std::as_const(*x));
    if (t_end == t0) {
      res.t = t;
      res.x = *x;
      return res;
    }
    const double dir = t_end > t0 ? 1.0 : -1.0;
    rhs(t, std::as_const(*x), *k1);
    res.rhs_evaluations = 1;
    g_.resize(events.size());
    for (std::size_t i = 0; i < events.size(); ++i) g_[i] = events[i].g(t, std::as_const(*x));
    candidates_.clear();
    candidates_.reserve(events.size());

    double h =
        o.h_init > 0.0 ? std::min(o.h_init, o.h_max) : initialStep(rhs, t, dir, *x, *k1, res);
    // Hairer's controller: fac11 = err^expo1 and fac = fac11 / facold^beta, the next step
    // h / fac with fac clamped to [1 / fac_max, 1 / fac_min]. Here as h times safety
    // err^-expo1 facold^beta clamped to [fac_min, fac_max], the powers of err^2 by
    // detail::ControllerPower (to about 2e-9 relative), no division: the next step waits for
    // this chain, and it is shorter than std::pow (on the hop of bench_integrator, a solve is
    // 6 % faster for polynomial approximations of log2 and exp2, 2-3 % more for the tables).
    // safety facold^beta, the part of the factor known before the step's error.
    const detail::ControllerPower& err_power = *err_power_;
    const detail::ControllerPower& facold_power = *facold_power_;
    double gain = o.safety * facold_power(kFacoldMin * kFacoldMin);
    const double t_scale = std::max(std::abs(t0), std::abs(t_end));
    bool reject = false;
    for (;;) {
      if (res.steps_accepted + res.steps_rejected >= o.max_steps) {
        res.status = IntegrationStatus::kMaxSteps;
        break;
      }
      if (!(0.1 * h > kEps * std::max(std::abs(t), t_scale))) {
        res.status = IntegrationStatus::kStepSizeUnderflow;
        break;
      }
      // Stretch the step to t_end by up to 1% rather than leave a sliver.
      const bool last = (t + 1.01 * dir * h - t_end) * dir >= 0.0;
      if (last) h = std::abs(t_end - t);
      const double t_new = last ? t_end : t + dir * h;
      const double hs = last ? t_end - t : dir * h;
      const double err2 = attempt(rhs, t, hs, t_new, *x, *k1, st, *x_new, *k7);
      res.rhs_evaluations += 6;
      if (err2 <= 1.0) {
        double h_new =
            h * std::clamp(gain * err_power(std::max(err2, 1e-300)), o.fac_min, o.fac_max);
        gain = o.safety * facold_power(std::max(err2, kFacoldMin * kFacoldMin));
        ++res.steps_accepted;
        bool dense_built = false;
        if (!events.empty() && locateEvents(rhs, events, t0, t, hs, t_new, *x, *x_new, *k1, st, *k7,
                                            res, dense_built)) {
          res.status = IntegrationStatus::kEvent;
          res.h_next = dir * std::min(h, o.h_max);
          if constexpr (!detail::kNoObserver<Observer> && !PointObserver<Observer, State>) {
            dense_.restrict(res.t);
            observer(std::as_const(dense_));
          }
          notifyPoint(observer, res.t, res.x);
          return res;
        }
        if constexpr (!detail::kNoObserver<Observer> && !PointObserver<Observer, State>) {
          if (!dense_built) dense_.build(t, hs, *x, *x_new, *k1, st.k3, st.k4, st.k5, st.k6, *k7);
          observer(std::as_const(dense_));
        }
        notifyPoint(observer, t_new, std::as_const(*x_new));
        std::swap(x, x_new);
        std::swap(k1, k7);  // FSAL
        t = t_new;
        h_new = std::min(h_new, o.h_max);
        if (reject) h_new = std::min(h_new, h);
        reject = false;
        h = h_new;
        if (last) {
          res.status = IntegrationStatus::kReachedEnd;
          break;
        }
      } else {
        // Hairer's h / min(1 / fac_min, fac11 / safety); err^2 is infinite or NaN if the step
        // left the domain of rhs or overflowed.
        h *= std::max(o.fac_min, o.safety * err_power(err2 <= 1e300 ? err2 : 1e300));
        reject = true;
        ++res.steps_rejected;
      }
    }
    res.t = t;
    res.x = *x;
    res.h_next = dir * h;
    return res;
  }

  /// Dormand–Prince 5th-order solution with fixed steps and no error control: ceil((t_end -
  /// t0) / h) equal steps (\p h shrunk to fit; its sign must be that of t_end - t0), 6 calls
  /// of \p rhs per step. For order checks and reproducible reference runs. \p observer:
  /// NoObserver or a PointObserver. Throws InputError on bad arguments.
  template <class Rhs, class Observer = NoObserver>
  requires OdeRhs<Rhs, State> IntegrationResult<State> integrateFixed(
      Rhs&& rhs, double t0, const State& x0, double t_end, double h,
      Observer&& observer = Observer{}) {
    static_assert(detail::kNoObserver<Observer> || PointObserver<Observer, State>,
                  "the observer must be callable as obs(double t, const State& x)");
    detail::checkProblem(t0, x0, t_end);
    const std::int64_t n = detail::fixedStepCount(t0, t_end, h);
    resize(x0.size());
    IntegrationResult<State> res;
    State* x = &xa_;
    State* x_new = &xb_;
    *x = x0;
    notifyPoint(observer, t0, std::as_const(*x));
    const double hs = n > 0 ? (t_end - t0) / static_cast<double>(n) : 0.0;
    double t = t0;
    if (n > 0) {
      rhs(t, std::as_const(*x), k1_);
      ++res.rhs_evaluations;
    }
    for (std::int64_t k = 1; k <= n; ++k) {
      const double t_new = k == n ? t_end : t0 + static_cast<double>(k) * hs;
      const double hk = t_new - t;
      stages(rhs, t, hk, t_new, *x, k1_, stages_);
      solution(hk, *x, k1_, stages_, *x_new);
      std::swap(x, x_new);
      t = t_new;
      res.rhs_evaluations += 5;
      if (k < n) {
        rhs(t, std::as_const(*x), k1_);
        ++res.rhs_evaluations;
      }
      notifyPoint(observer, t, std::as_const(*x));
    }
    res.t = t_end;
    res.x = *x;
    res.steps_accepted = n;
    return res;
  }

 private:
  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  static constexpr double kFacoldMin = 1e-4;  // Hairer's floor of err_prev

  struct Candidate {
    double t;
    std::size_t index;
    bool rising;
  };

  /// The stage argument and stages 2..6 of a step.
  struct Stages {
    State xs;
    State k2;
    State k3;
    State k4;
    State k5;
    State k6;
  };

  /// Whether integrate() keeps its state, first and last stages, stages 2..6 and stage
  /// argument in locals of its own rather than in the members: for fixed-size states (no
  /// allocation). With the right-hand side inlined into the step loop, GCC then places them
  /// itself (registers and stack slots), and no store to them can alias what the right-hand side
  /// reads through its references: on the hop of bench_integrator a solve is 5-7 % faster so,
  /// and 3 % slower with the right-hand side out of line (docs/simulation.md).
  /// Dynamic-size states use the members, so that one instance reused for many solves
  /// allocates once.
  static constexpr bool kLocalWork = State::SizeAtCompileTime != Eigen::Dynamic;

  void resize(Eigen::Index n) {
    xa_.resize(n);
    xb_.resize(n);
    xe_.resize(n);
    k1_.resize(n);
    k7_.resize(n);
    stages_.xs.resize(n);
    stages_.k2.resize(n);
    stages_.k3.resize(n);
    stages_.k4.resize(n);
    stages_.k5.resize(n);
    stages_.k6.resize(n);
    dense_.resize(n);
  }

  template <class Observer>
  static void notifyPoint(Observer& observer, double t, const State& x) {
    if constexpr (!detail::kNoObserver<Observer> && PointObserver<Observer, State>) {
      observer(t, x);
    }
  }

  /// Stages 2..6 of a step of size \p h from (\p t, \p x), given \p k1 = f(t, x), into
  /// st.k2..st.k6; \p t_new is t + h as the caller rounds it (the time of stage 6). Each stage
  /// argument is x + sum_j (h a_ij) k_j summed from k1 on, so that the stage just computed
  /// enters last: one multiply-add between a call of \p rhs and the next one's argument.
  template <class Rhs>
  static void stages(Rhs& rhs, double t, double h, double t_new, const State& x, const State& k1,
                     Stages& st) {
    using namespace dopri5;
    using detail::combine;
    using detail::term;
    combine(st.xs, x, term(h * a21, k1));
    rhs(t + c2 * h, std::as_const(st.xs), st.k2);
    combine(st.xs, x, term(h * a31, k1), term(h * a32, st.k2));
    rhs(t + c3 * h, std::as_const(st.xs), st.k3);
    combine(st.xs, x, term(h * a41, k1), term(h * a42, st.k2), term(h * a43, st.k3));
    rhs(t + c4 * h, std::as_const(st.xs), st.k4);
    combine(st.xs, x, term(h * a51, k1), term(h * a52, st.k2), term(h * a53, st.k3),
            term(h * a54, st.k4));
    rhs(t + c5 * h, std::as_const(st.xs), st.k5);
    combine(st.xs, x, term(h * a61, k1), term(h * a62, st.k2), term(h * a63, st.k3),
            term(h * a64, st.k4), term(h * a65, st.k5));
    rhs(t_new, std::as_const(st.xs), st.k6);
  }

  /// The 5th-order solution at the end of the step of size \p h from \p x whose stages are
  /// \p k1, st.k3..st.k6, into \p out.
  static void solution(double h, const State& x, const State& k1, const Stages& st, State& out) {
    using namespace dopri5;
    using detail::term;
    detail::combine(out, x, term(h * b1, k1), term(h * b3, st.k3), term(h * b4, st.k4),
                    term(h * b5, st.k5), term(h * b6, st.k6));
  }

  /// One attempted step of size \p h from (\p t, \p x) with \p k1 = f(t, x): the stages, the
  /// 5th-order solution into \p x_new and \p k7 = f(t_new, x_new). Returns the square of
  /// Hairer's RMS error norm of the step, mean over i of (err_i / sk_i)^2 with err =
  /// h sum_j e_j k_j and sk_i = abs_tol + rel_tol max(|x_i|, |x_new,i|): infinite or NaN if
  /// the step overflowed or rhs returned non-finite values.
  template <class Rhs>
  double attempt(Rhs& rhs, double t, double h, double t_new, const State& x, const State& k1,
                 Stages& st, State& x_new, State& k7) {
    using namespace dopri5;
    stages(rhs, t, h, t_new, x, k1, st);
    solution(h, x, k1, st, x_new);
    rhs(t_new, std::as_const(x_new), k7);
    // k7 enters last and the weights 1 / sk do not depend on it: only its term, a square and
    // the sum wait for the last call of rhs, the rest can be formed while it runs.
    const Eigen::Index n = detail::stateSize(x);
    const double atol = options_.abs_tol;
    const double rtol = options_.rel_tol;
    const double *xp = x.data(), *xn = x_new.data(), *p1 = k1.data(), *p3 = st.k3.data(),
                 *p4 = st.k4.data(), *p5 = st.k5.data(), *p6 = st.k6.data(), *p7 = k7.data();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double sk_inv = 1.0 / (atol + rtol * std::max(std::abs(xp[i]), std::abs(xn[i])));
      const double e =
          (e1 * p1[i] + e3 * p3[i] + e4 * p4[i] + e5 * p5[i] + e6 * p6[i] + e7 * p7[i]) * sk_inv;
      sum += e * e;
    }
    return sum * (h * h / static_cast<double>(n));
  }

  /// Hairer's HINIT for order 5: a step from the scales of x and f = \p k1 and an estimate of
  /// the second derivative by one explicit Euler step (one call of \p rhs).
  template <class Rhs>
  [[gnu::noinline]] double initialStep(Rhs& rhs, double t, double dir, const State& x,
                                       const State& k1, IntegrationResult<State>& res) {
    const DopriOptions& o = options_;
    const auto sk = o.abs_tol + o.rel_tol * x.cwiseAbs().array();
    const double dnf = (k1.array() / sk).square().sum();
    const double dny = (x.array() / sk).square().sum();
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
    h = std::min(h, o.h_max);
    State& xs = stages_.xs;
    State& k2 = stages_.k2;
    xs.noalias() = x + (dir * h) * k1;
    rhs(t + dir * h, std::as_const(xs), k2);
    ++res.rhs_evaluations;
    const double der2 = std::sqrt(((k2 - k1).array() / sk).square().sum()) / h;
    const double der12 = std::max(der2, std::sqrt(dnf));
    const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 0.2);
    h = std::min({100.0 * h, h1, o.h_max});
    return std::isfinite(h) && h > 0.0 ? h : 1e-6;
  }

  /// Checks the accepted step [t, t_new] from \p x to \p x_new (stages \p k1, \p st,
  /// \p k7) for event crossings, records the hits in \p res in time order, and returns true if
  /// a terminal one stopped the integration (res.t and res.x set to it). Builds dense_ if it
  /// needs it.
  template <class Rhs>
  [[gnu::noinline]] bool locateEvents(Rhs& rhs, std::span<const Event<State>> events, double t0,
                                      double t, double h, double t_new, const State& x,
                                      const State& x_new, const State& k1, Stages& st,
                                      const State& k7, IntegrationResult<State>& res,
                                      bool& dense_built) {
    const DopriOptions& o = options_;
    candidates_.clear();
    for (std::size_t i = 0; i < events.size(); ++i) {
      const Event<State>& ev = events[i];
      const double ga = g_[i];
      const double gb = ev.g(t_new, x_new);
      g_[i] = gb;
      const bool rising = ga < 0.0 && gb >= 0.0;
      const bool falling = ga > 0.0 && gb <= 0.0;
      if (!(rising && ev.direction != EventDirection::kFalling) &&
          !(falling && ev.direction != EventDirection::kRising)) {
        continue;
      }
      if (!dense_built) {
        dense_.build(t, h, x, x_new, k1, st.k3, st.k4, st.k5, st.k6, k7);
        dense_built = true;
      }
      const auto g_on_step = [&](double tt) {
        dense_.evaluate(tt, xe_);
        return ev.g(tt, std::as_const(xe_));
      };
      const RootResult root =
          brentRoot(g_on_step, t, t_new, ga, gb, o.event_time_tol, o.event_max_evaluations);
      if (std::abs(root.x - t0) <= 2.0 * o.event_time_tol) continue;  // the one we started on
      candidates_.push_back({root.x, i, rising});
    }
    if (candidates_.empty()) return false;
    const double dir = h > 0.0 ? 1.0 : -1.0;
    std::stable_sort(
        candidates_.begin(), candidates_.end(),
        [dir](const Candidate& a, const Candidate& b) { return dir * a.t < dir * b.t; });
    for (const Candidate& c : candidates_) {
      EventHit<State> hit;
      hit.index = c.index;
      hit.t = c.t;
      hit.rising = c.rising;
      hit.terminal = events[c.index].terminal;
      if (o.refine_event_state && c.t != t) {
        // One Dormand–Prince step from (t, x) to the event time; k1 is still f(t, x). It
        // overwrites st, which the dense output no longer needs.
        const double he = c.t - t;
        stages(rhs, t, he, c.t, x, k1, st);
        res.rhs_evaluations += 5;
        hit.x.resize(x.size());
        solution(he, x, k1, st, hit.x);
      } else {
        hit.x.resize(x.size());
        dense_.evaluate(c.t, hit.x);
      }
      res.events.push_back(std::move(hit));
      if (res.events.back().terminal) {
        res.t = c.t;
        res.x = res.events.back().x;
        return true;
      }
    }
    return false;
  }

  DopriOptions options_;
  // x^-(0.2 - 0.75 beta) / 2 and x^(beta / 2): err^-expo1 and facold^beta from err^2.
  const detail::ControllerPower* err_power_{nullptr};
  const detail::ControllerPower* facold_power_{nullptr};
  State xa_;  // the state at the start and at the end of a step, in turns (dynamic size)
  State xb_;
  State xe_;  // dense output sample for event functions
  State k1_;  // k1_ and k7_ are the first and last stages, in turns (FSAL; dynamic size)
  State k7_;
  Stages stages_;  // stage argument and stages 2..6 (dynamic size; initialStep(), fixed steps)
  DopriDenseOutput<State> dense_;
  std::vector<double> g_;              // event functions at the start of the current step
  std::vector<Candidate> candidates_;  // crossings found in the current step
};

/// Rk4<State>::integrate() with a temporary integrator.
template <OdeState State, class Rhs, class Observer = NoObserver>
requires OdeRhs<Rhs, State> IntegrationResult<State> integrateRk4(
    Rhs&& rhs, double t0, const State& x0, double t_end, double h,
    Observer&& observer = Observer{}) {
  Rk4<State> rk4;
  return rk4.integrate(std::forward<Rhs>(rhs), t0, x0, t_end, h, std::forward<Observer>(observer));
}

/// Dopri5<State>::integrate() with a temporary integrator.
template <OdeState State, class Rhs, class Observer = NoObserver>
requires OdeRhs<Rhs, State> IntegrationResult<State> integrateDopri5(
    Rhs&& rhs, double t0, const State& x0, double t_end, const DopriOptions& options = {},
    std::type_identity_t<std::span<const Event<State>>> events = {},
    Observer&& observer = Observer{}) {
  Dopri5<State> dopri(options);
  return dopri.integrate(std::forward<Rhs>(rhs), t0, x0, t_end, events,
                         std::forward<Observer>(observer));
}

}  // namespace cliffhop::dynamics
