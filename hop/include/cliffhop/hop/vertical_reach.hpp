#pragma once
/// \file vertical_reach.hpp
/// How high one hop climbs on a given propellant (the paper's Fig. 4): burn it all at full
/// thrust straight up, then coast to the apex. In uniform gravity this is the closed-form
/// burn-coast; in inverse-square gravity the burn is integrated and the coast follows from
/// energy, so that a hop of kilometres on Phobos is right and one above escape speed is
/// flagged as never coming back.

#include <string>

#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/dynamics/robot_params.hpp"

namespace cliffhop::hop {

/// The outcome of a vertical full-thrust hop.
struct VerticalReach {
  bool lifts{false};           ///< thrust-to-weight ratio above 1: the robot leaves the ground
  bool escapes{false};         ///< burn-out speed at or above the local escape speed
  double rise{0.0};            ///< apex height above the start [m] (infinite when escaping)
  double burn_time{0.0};       ///< duration of the burn [s]
  double flight_time{0.0};     ///< burn + coast to the apex [s] (infinite when escaping)
  double burnout_speed{0.0};   ///< vertical speed at burn-out [m/s]
  double burnout_height{0.0};  ///< height at burn-out [m]
  double escape_speed{0.0};    ///< local escape speed at burn-out [m/s] (infinite if uniform)
};

/// Burn \p propellant [kg] straight up from rest at full thrust with take-off mass \p mass [kg]
/// (0: the robot's mass), then coast to the apex.
[[nodiscard]] VerticalReach verticalReach(const dynamics::RobotParams& robot,
                                          const dynamics::GravityField& gravity, double propellant,
                                          double mass = 0.0);

}  // namespace cliffhop::hop
