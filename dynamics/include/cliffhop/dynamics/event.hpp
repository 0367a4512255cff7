#pragma once
/// \file event.hpp
/// Events of an integration: a scalar function g(t, x) whose sign changes mark something
/// happening (touchdown z = 0, burn end, tether taut). The adaptive integrator checks the
/// sign of g at the end of every accepted step and locates each crossing on the step's dense
/// output with Brent's method.

#include <cstddef>
#include <functional>
#include <string>

#include "cliffhop/dynamics/ode_state.hpp"

namespace cliffhop::dynamics {

/// Which sign changes of g count.
enum class EventDirection {
  kRising,   ///< g goes from negative to non-negative
  kFalling,  ///< g goes from positive to non-positive
  kBoth,     ///< either
};

/// An event function and what to do when it crosses zero.
///
/// A crossing is a change of sign of g between the ends of an accepted step (a zero at the end
/// of a step counts; a zero at the start is the end of the previous one, or the initial point,
/// and never counts again). Two crossings of one event inside a single step cancel and are not
/// seen: bound the step with DopriOptions::h_max if g can oscillate faster than the solution.
/// A crossing located within 2 DopriOptions::event_time_tol of the initial time is ignored, so
/// that restarting from the state an event stopped at does not fire it again.
template <OdeState State>
struct Event {
  /// g(t [s], x): the event happens where it crosses zero. Must be continuous in t along the
  /// solution.
  std::function<double(double t, const State& x)> g{};
  EventDirection direction{EventDirection::kBoth};  ///< crossings that count
  bool terminal{false};  ///< stop the integration at the first counted crossing
  std::string name{};    ///< for messages and reports, may be empty
};

/// One event that fired.
template <OdeState State>
struct EventHit {
  std::size_t index{0};  ///< position of the event in the list given to the integrator
  double t{0.0};         ///< time of the crossing [s], located to DopriOptions::event_time_tol
  State x;               ///< state at t
  bool rising{false};    ///< true if g went from negative to non-negative
  bool terminal{false};  ///< the event was terminal (integration stopped at t)
};

}  // namespace cliffhop::dynamics
