#pragma once
/// \file dense_output.hpp
/// The continuous extension of one Dormand–Prince 5(4) step: a 4th-order polynomial in
/// time through the step's start and end points (Hairer, Nørsett & Wanner I, II.6, eq. 6.12
/// and their code DOPRI5/CONTD5). It lets the solution be evaluated anywhere inside an
/// accepted step at the cost of a few vector operations, with no extra right-hand side calls;
/// event location runs on it.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "cliffhop/dynamics/dopri5_tableau.hpp"
#include "cliffhop/dynamics/ode_state.hpp"

namespace cliffhop::dynamics {

/// The solution over one DOPRI5 step [tStart(), tEnd()] as a polynomial in time.
template <OdeState State>
class DopriDenseOutput {
 public:
  /// Sizes the coefficient vectors for states of dimension \p n (no-op for fixed sizes).
  void resize(Eigen::Index n) {
    r1_.resize(n);
    r2_.resize(n);
    r3_.resize(n);
    r4_.resize(n);
    r5_.resize(n);
  }

  /// Builds the extension of the step from (\p t, \p x) with step size \p h to \p x_new, from
  /// its stages k1..k7 (k7 = f(t + h, x_new)). Valid over the whole step until restrict()ed.
  void build(double t, double h, const State& x, const State& x_new, const State& k1,
             const State& k3, const State& k4, const State& k5, const State& k6, const State& k7) {
    assert(h != 0.0);
    t_start_ = t;
    h_ = h;
    t_end_ = t + h;
    r1_ = x;
    r2_ = x_new - x;           // ydiff
    r3_ = h * k1 - r2_;        // bspl
    r4_ = r2_ - h * k7 - r3_;  // ydiff - h k7 - bspl
    r5_.noalias() = h * (dopri5::d1 * k1 + dopri5::d3 * k3 + dopri5::d4 * k4 + dopri5::d5 * k5 +
                         dopri5::d6 * k6 + dopri5::d7 * k7);
  }

  /// Shortens the valid interval to [tStart(), \p t_end] (an integration stopped by an event).
  void restrict(double t_end) {
    assert((t_end - t_start_) * (t_start_ + h_ - t_end) >= 0.0);
    t_end_ = t_end;
  }

  /// Start of the step [s].
  [[nodiscard]] double tStart() const noexcept { return t_start_; }
  /// End of the valid interval [s] (the step's end unless restricted); before tStart() when
  /// integrating backwards.
  [[nodiscard]] double tEnd() const noexcept { return t_end_; }
  /// Signed step size [s].
  [[nodiscard]] double stepSize() const noexcept { return h_; }

  /// Writes the solution at \p t into \p x. \p t must lie in the step (up to rounding);
  /// outside it this is an extrapolation of poor accuracy.
  void evaluate(double t, State& x) const {
    assert(h_ != 0.0);
    const double s = (t - t_start_) / h_;
    assert(s >= -1e-9 && s <= 1.0 + 1e-9);
    const double s1 = 1.0 - s;
    x.noalias() = r1_ + s * (r2_ + s1 * (r3_ + s * (r4_ + s1 * r5_)));
  }

  /// The solution at \p t (allocates for dynamic states; see evaluate()).
  [[nodiscard]] State operator()(double t) const {
    State x(r1_.size());
    evaluate(t, x);
    return x;
  }

 private:
  double t_start_{0.0};
  double t_end_{0.0};
  double h_{0.0};
  State r1_;
  State r2_;
  State r3_;
  State r4_;
  State r5_;
};

}  // namespace cliffhop::dynamics
