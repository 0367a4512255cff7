#pragma once
/// \file burn_coast.hpp
/// The closed-form reference hop: a vertical full-thrust burn followed by a coast to the apex,
/// in uniform gravity, with the mass falling as dm/dt = -T/(Isp g0). On a flat vertical wall
/// with no clearance or approach constraint this is the least-propellant way straight up
/// (a bang–coast arc), so the optimisers are tested against it. Also the impulsive lower bound
/// that no finite-thrust hop can beat.

#include <optional>

namespace cliffhop::hop {

/// A vertical burn–coast hop.
struct BurnCoastHop {
  double burn_time{0.0};       ///< duration of the full-thrust burn [s]
  double coast_time{0.0};      ///< duration of the coast from burn-out to the apex [s]
  double flight_time{0.0};     ///< burn + coast [s]
  double burnout_speed{0.0};   ///< vertical speed at burn-out [m/s]
  double burnout_height{0.0};  ///< height gained during the burn [m]
  double rise{0.0};            ///< height of the apex above the start [m]
  double propellant{0.0};      ///< propellant burnt [kg]
};

/// The hop of a burn of \p burn_time [s] at thrust \p thrust [N] from mass \p m0 [kg] with
/// specific impulse \p isp [s] in gravity \p g [m/s^2]. Requires thrust > m0 g and a burn that
/// leaves mass aboard (checked by assertion: callers validate user input first).
[[nodiscard]] BurnCoastHop burnCoastForBurnTime(double m0, double thrust, double isp, double g,
                                                double burn_time);

/// The burn–coast hop whose apex is \p rise [m] above the start, or nothing when the thruster
/// cannot lift the robot (thrust-to-weight ratio T/(m0 g) <= 1).
[[nodiscard]] std::optional<BurnCoastHop> burnCoastForRise(double m0, double thrust, double isp,
                                                           double g, double rise);

/// Propellant of the ideal impulsive hop that rises \p rise [m]: a single kick of
/// delta-v = sqrt(2 g d), m0 (1 - exp(-sqrt(2 g d)/(Isp g0))) [kg]. A lower bound for every
/// finite-thrust hop of the same rise.
[[nodiscard]] double impulsivePropellantBound(double m0, double isp, double g, double rise);

}  // namespace cliffhop::hop
