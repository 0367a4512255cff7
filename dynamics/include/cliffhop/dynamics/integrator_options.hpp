#pragma once
/// \file integrator_options.hpp
/// The options of the adaptive Dormand–Prince integrator (integrator.hpp) and their check,
/// apart from the integrator: a parameter struct holds them without the steppers.

#include <cmath>
#include <limits>
#include <string>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::dynamics {

/// Options of the adaptive Dormand–Prince integrator.
///
/// A step is accepted when the root mean square over the components of
/// err_i / (abs_tol + rel_tol max(|x_i|, |x_new,i|)) is at most 1, err being the difference of
/// the 5th- and embedded 4th-order solutions (Hairer's norm). The next step size is
/// h fac with fac = safety err^(-(0.2 - 0.75 beta)) err_prev^beta clamped to
/// [fac_min, fac_max], err_prev being the error of the last accepted step (floored at 1e-4);
/// a PI controller, beta = 0 giving the classic err^(-1/5) rule. After a rejection the step
/// only shrinks, and the step following a rejection does not grow (Hairer's DOPRI5). The
/// powers are computed to about 2e-9 relative (the bounds fac_min, fac_max exactly).
struct DopriOptions {
  double rel_tol{1e-9};   ///< relative tolerance per component [-], >= 0
  double abs_tol{1e-12};  ///< absolute tolerance per component [units of the state], >= 0
  double h_init{0.0};     ///< magnitude of the first step [s]; 0 chooses it (Hairer's HINIT)
  double h_max{std::numeric_limits<double>::infinity()};  ///< largest step magnitude [s], > 0
  int max_steps{1000000};          ///< attempted steps (accepted + rejected) before giving up, > 0
  double safety{0.9};              ///< safety factor of the controller, in (0, 1]
  double fac_min{0.2};             ///< smallest ratio of new to old step size, in (0, 1]
  double fac_max{10.0};            ///< largest ratio of new to old step size, >= 1
  double beta{0.04};               ///< PI (Lund) stabilisation exponent, in [0, 0.2]
  double event_time_tol{1e-12};    ///< width of the final bracket of an event time [s], > 0
  int event_max_evaluations{100};  ///< evaluations of g per located event, > 0
  /// Event states from one Dormand–Prince step from the start of the step to the event time
  /// (5th order, 5 more right-hand side calls per event) instead of the 4th-order dense output.
  bool refine_event_state{true};
};

/// Throws InputError naming the first invalid field of \p o.
inline void validate(const DopriOptions& o) {
  const auto bad = [](const char* key, const std::string& rule, double value) {
    throw InputError("must be " + rule + ", got " + formatNumber(value), key);
  };
  if (!(o.rel_tol >= 0.0) || !std::isfinite(o.rel_tol)) bad("rel_tol", ">= 0", o.rel_tol);
  if (!(o.abs_tol >= 0.0) || !std::isfinite(o.abs_tol)) bad("abs_tol", ">= 0", o.abs_tol);
  if (o.rel_tol == 0.0 && o.abs_tol == 0.0) bad("abs_tol", "> 0 when rel_tol is 0", o.abs_tol);
  if (!(o.h_init >= 0.0) || !std::isfinite(o.h_init)) bad("h_init", ">= 0 s", o.h_init);
  if (!(o.h_max > 0.0)) bad("h_max", "> 0 s", o.h_max);
  if (o.max_steps <= 0) bad("max_steps", "> 0", o.max_steps);
  if (!(o.safety > 0.0 && o.safety <= 1.0)) bad("safety", "in (0, 1]", o.safety);
  if (!(o.fac_min > 0.0 && o.fac_min <= 1.0)) bad("fac_min", "in (0, 1]", o.fac_min);
  if (!(o.fac_max >= 1.0) || !std::isfinite(o.fac_max)) bad("fac_max", ">= 1", o.fac_max);
  if (!(o.beta >= 0.0 && o.beta <= 0.2)) bad("beta", "in [0, 0.2]", o.beta);
  if (!(o.event_time_tol > 0.0) || !std::isfinite(o.event_time_tol)) {
    bad("event_time_tol", "> 0 s", o.event_time_tol);
  }
  if (o.event_max_evaluations <= 0) bad("event_max_evaluations", "> 0", o.event_max_evaluations);
}

}  // namespace cliffhop::dynamics
