#pragma once
/// \file budget.hpp
/// How far a formation climbs on the propellant it carries, and how long it takes, for a
/// fixed gait: every robot in turn (or n at a time) hops the same distance straight up, as in
/// the paper (Sec. V: 4 robots, 1 kg each, Mars: 254 m in 1200 s). Each hop is the closed-form
/// least-propellant burn-coast (hop_optimizer agrees with it within 0.001 %), in the body's
/// surface gravity.

#include <string>

#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::analysis {

/// How the propellant of successive hops is counted.
enum class PropellantAccounting {
  /// The paper's: every hop costs what the first one does (5 g at 3 kg), although the robot
  /// gets lighter as it burns.
  kFirstHop,
  /// Each hop at the robot's mass at that hop: later hops of the same rise cost less.
  kMassAware,
};

/// A fixed gait.
struct GaitOptions {
  double hop_rise{1.27};  ///< rise of every hop [m] (the paper: 1.27 m)
  int hop_at_once{1};     ///< robots hopping at the same time, 1 .. N-1
  double throttle{1.0};   ///< thrust as a fraction of the engine's largest, (0, 1]
  double dwell{0.0};      ///< time to grip and settle after each hop [s] (the paper: 0)
  PropellantAccounting accounting{PropellantAccounting::kFirstHop};
};

/// What a gait achieves.
struct ClimbBudget {
  bool feasible{false};   ///< the thruster can lift the robot at this throttle
  std::string reason;     ///< why not, when not feasible
  double climb{0.0};      ///< height the formation climbs [m]
  double time{0.0};       ///< time it takes [s]
  int hops_per_robot{0};  ///< hops each robot makes
  int cycles{0};          ///< rounds of the gait (each round moves the formation one rise)
  double hop_time{0.0};   ///< duration of the first hop [s]
  double first_hop_propellant{0.0};  ///< propellant of the first hop [kg]
  double last_hop_propellant{0.0};   ///< propellant of the last hop [kg]
  /// Propellant the next hop would need, the one there is too little left for [kg]: with
  /// propellant_left it gives the climb's continuous relaxation (fractionalHops).
  double next_hop_propellant{0.0};
  double propellant_left{0.0};  ///< propellant each robot has left [kg]
  double final_mass{0.0};       ///< mass of each robot at the end [kg]

  /// Hops per robot counting the last, partial one: hops_per_robot + propellant_left /
  /// next_hop_propellant. Continuous in the rise and the throttle where hops_per_robot jumps,
  /// so an optimiser can climb it (gait_optimizer.hpp) [-].
  [[nodiscard]] double fractionalHops() const noexcept {
    return next_hop_propellant > 0.0 ? hops_per_robot + propellant_left / next_hop_propellant
                                     : hops_per_robot;
  }
};

/// The budget of \p gait for \p scenario's formation, body and robot, with \p propellant [kg]
/// per robot. Throws InputError for a gait outside its ranges.
[[nodiscard]] ClimbBudget fixedGaitBudget(const planner::Scenario& scenario, double propellant,
                                          const GaitOptions& gait);

}  // namespace cliffhop::analysis
